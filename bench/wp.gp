# wp.gp - the work-precision figure of `make bench-wp` (bench/bench-wp.c):
# gnuplot -e "datafile='bench-wp.dat'; outfile='work-precision.png'" wp.gp
set terminal pngcairo size 1500,520 font "DejaVu Sans,12" enhanced
set output outfile
set multiplot layout 1,3 title "Error after the horizon against the time of a sweep point (700 forcing periods), one core" font ",13"
set logscale xy
set format x "10^{%L}"
set format y "10^{%L}"
set xlabel "seconds per sweep point"
set grid lc rgb "#dddddd"
set key bottom left samplen 2 font ",10"
m(s) = strcol(1) eq s ? $3 : NaN
do for [c=0:2] {
    set title sprintf("%s", c == 0 ? "mesh: impacts off, ω 1.2, 10 periods" : c == 1 ? "impact: a bounce a period, ω 2.0, 10 periods" : "chaos: impacts, ω 1.1, 2 periods") enhanced
    set ylabel (c == 0 ? "max |Δx̄|, |Δx̄'|" : "")
    plot datafile index c using 5:(m("rk4-graded")) with linespoints lw 2 pt 7 lc rgb "#0072B2" title "rk4, graded ends", \
         datafile index c using 5:(m("rk4-plain")) with linespoints lw 2 pt 5 dt 2 lc rgb "#56B4E9" title "rk4, plain", \
         datafile index c using 5:(m("rkf45")) with linespoints lw 2 pt 9 lc rgb "#E69F00" title "rkf45", \
         datafile index c using 5:(m("rk8pd")) with linespoints lw 2 pt 11 lc rgb "#009E73" title "rk8pd"
}
unset multiplot
