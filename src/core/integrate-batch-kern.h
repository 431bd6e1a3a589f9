/* integrate-batch-kern.h - the lanes' kernel: one block of VW lanes from
 * interval i on, interval after interval, until a lane needs the scalar
 * code (integrate-batch.c includes this once per instruction set, with VW
 * the doubles of one vector and KNAME the names).  Each line is the line
 * of integrate-fast.c it is named after, on vectors of VW lanes; the two
 * sides of MESH and of IMPACT share one computation, each lane's
 * coefficients selected by its side (a selection moves bits, it rounds
 * nothing).  The modes, the episode's constants and the lanes taking part
 * do not change inside the loop (only the scalar code changes them), so
 * the loop computes only the modes the block has. */

#define KV KNAME(v)
#define KL KNAME(l)
typedef double KV __attribute__((vector_size(VW * sizeof(double))));
typedef long KL __attribute__((vector_size(VW * sizeof(long))));

static inline __attribute__((always_inline)) KV
KNAME(ld)(const double *p)
{
    KV r;
    memcpy(&r, p, sizeof r);
    return r;
}

static inline __attribute__((always_inline)) void
KNAME(st)(double *p, KV v)
{
    memcpy(p, &v, sizeof v);
}

static inline __attribute__((always_inline)) KV
KNAME(sel)(KL m, KV a, KV b)
{
    return (KV)(((KL)a & m) | ((KL)b & ~m));
}

/* 1 when a lane of m is set.  A mask is all ones or all zeros in each
 * lane, so on x86-64 one instruction says it: vptestmq (any bit) on
 * AVX-512, vmovmskpd (the sign bits) on AVX2; elsewhere the lanes' OR,
 * folded in halves.  Measured (bench-batch, 8 lanes, AVX-512): the fold's
 * three shuffles and ORs, three times a step, were 3-4 % of the lanes'
 * time without impacts. */
static inline __attribute__((always_inline)) int
KNAME(any)(KL m)
{
#if VW == 8 && defined(IB_X86)
    return _mm512_test_epi64_mask((__m512i)m, (__m512i)m) != 0;
#elif VW == 4 && defined(IB_X86)
    return _mm256_movemask_pd((__m256d)m) != 0;
#else
#if VW == 8
    m |= __builtin_shuffle(m, (KL){4, 5, 6, 7, 0, 1, 2, 3});
#endif
#if VW >= 4
    m |= __builtin_shuffle(m, (KL){2, 3, 0, 1
#if VW == 8
                                       , 6, 7, 4, 5
#endif
                                   });
#endif
    return (m[0] | m[1]) != 0;
#endif
}

static inline __attribute__((always_inline)) KV
KNAME(set1)(double c)
{
    KV r;
    for (int j = 0; j < VW; j++)
        r[j] = c;
    return r;
}

/* The contact-law bracket of fast_impact (SD_BRACKET_DN). */
static inline __attribute__((always_inline)) KV
KNAME(bracket)(KL clamped, KV k, KV lam, KV cvc, KV dd, KV ddv, KV dn)
{
    const KV r = (k + lam * ddv) * dn + cvc * ddv, r0 = cvc * ddv;
    return KNAME(sel)(clamped, KNAME(set1)(0.0), KNAME(sel)(dd > 0.0, r, r0));
}

/* Row j of table t at the lanes' indices k (a gather, lane by lane). */
static inline __attribute__((always_inline)) KV
KNAME(gather)(const double *t, KL k)
{
    KV r;
    for (int j = 0; j < VW; j++)
        r[j] = t[k[j]];
    return r;
}

/* sd_pow109 (pow109.h) of every lane whose d is in [2^-900, 2^900], in its
 * operations in its order, so that each lane's value is the scalar one's
 * bit for bit (test-batch checks this over a million d); the caller
 * selects the lanes outside the range, whose d is replaced by 1 here so
 * that every table index stays in the table.  The two integer steps the
 * vector units lack are exact rewrites: floor(eo / 9) is (eo * 7282) >> 16
 * for every eo in [900, 2700] (7282 / 2^16 exceeds 1/9 by 3e-5 of itself,
 * less than the 1/9 - 8/9 margin there), and the double of e comes from
 * the bits of 2^52 + 2^20 + e, from which 2^52 + 2^20 is subtracted:
 * both values are exact, so (double)e is matched exactly. */
static inline __attribute__((always_inline)) KV
KNAME(pow109)(KL in, KV d0)
{
    const KV d = KNAME(sel)(in, d0, KNAME(set1)(1.0));
    KL b;
    memcpy(&b, &d, sizeof b);
    const KL e = (b >> 52) - 1023;
    const KL eo = e + 1800, q9 = (eo * 7282) >> 16;
    const KL q = q9 - 200, r = eo - ((q9 << 3) + q9);
    const KL i = (b >> 45) & (SD_POW109_N - 1);
    const KL mb = (b & 0x000fffffffffffffLL) | 0x3ff0000000000000LL;
    const KL cb = (b & 0x000fe00000000000LL) | 0x3ff0100000000000LL;
    const KL sb = (e + q + 1023) << 52;
    const KL eb = (e + (1LL << 20)) | 0x4330000000000000LL;
    KV m, c, s, ed;
    memcpy(&m, &mb, sizeof m);
    memcpy(&c, &cb, sizeof c);
    memcpy(&s, &sb, sizeof s);
    memcpy(&ed, &eb, sizeof ed);
    ed -= 0x1p52 + 0x1p20;
    const KV t = (m - c) * KNAME(gather)(sd_pow109_ic, i);
    const KV x = m - 1.0;
    const KV lnd = ed * 0x1.62e42fefa39efp-1 + x * (1.0 - x * (0.5 - x * (1.0 / 3.0)));
    const KL ai = (r * SD_POW109_N + i) << 1;
    const KV Ah = KNAME(gather)(&sd_pow109_a[0][0][0], ai);
    const KV Al = KNAME(gather)(&sd_pow109_a[0][0][1], ai);
    const KV dl = 0x1.c71c71c71c71cp-55 * lnd;
    const KV ah = Ah * s;
    const KV al = Al * s + ah * dl;
    const KV aht = (ah * (1.0 + dl)) * t;
    const KV t2 = t * t, t4 = t2 * t2;
    const KV Q = ((0x1.1c71c71c71c72p+0 + t * 0x1.f9add3c0ca458p-5)
                  + t2 * (-0x1.2ba96109f31fcp-6 + t * 0x1.1b038650820fcp-7))
                 + t4 * (-0x1.4709c307b2bcep-8 + t * 0x1.a7f035b4a553ap-9);
    return ah + (al + aht * Q);
}

/* d^n of the lanes in mask (0 for d <= 0, SD_POWN): sd_pow109 of the lanes
 * with the default index in its range as vectors, the others lane by lane.
 * Measured (bench-batch, boundary impacts, 8 lanes): the lane-by-lane form
 * for every lane was a sixth of the whole sweep's time. */
static inline __attribute__((always_inline)) KV
KNAME(pown)(KL mask, KV dd, const double *p109, const double *nn)
{
    const KL pos = mask & (dd > 0.0);
    const KL in = pos & (KNAME(ld)(p109) != 0.0) & (dd >= 0x1p-900) & (dd <= 0x1p900);
    KV r = KNAME(sel)(in, KNAME(pow109)(in, dd), KNAME(set1)(0.0));
    const KL rest = pos & ~in;
    if (KNAME(any)(rest))
        for (int j = 0; j < VW; j++)
            if (rest[j])
                r[j] = p109[j] != 0.0 ? sd_pow109(dd[j]) : pow(dd[j], nn[j]);
    return r;
}

#define LV(f) (lv + (size_t)(f) * cap + (size_t)l0)
#define LDL(f) KNAME(ld)(LV(f))
#define LDT(f) \
    ((uni >> (f)) & 1u ? KNAME(set1)(TU[f]) : KNAME(ld)(T0 + (size_t)(f) * cap))
#define STG(s, f) LDT(IB_TS + 9 * (s) + (f))

/* A block's loop-invariant masks and constants and its carried state,
 * between the steps of KNAME(run) (a local of always-inlined functions:
 * the compiler keeps it in registers). */
typedef struct KNAME(blk) {
    int l0, hasG, hasM, hasI, hasR, hasPk, hasBK;
    KL act, isG, isM, isI, back, ring, peaks, clamped, nocap, graded, evout;
    KV mdv, D, xb, c, negD, off, lam, cvc, Lg, nn, sg;
    const double *p109, *nnp;
    KV x, v, pmax, pmin, fpk, dmx, d, dv, dn, nd0;
} KNAME(blk);

/* The block's start: its masks, constants and state from the vectors. */
static inline __attribute__((always_inline)) void
KNAME(init)(integ_batch *b, int l0, KNAME(blk) *kb)
{
    const size_t cap = (size_t)b->cap;
    double *lv = b->lv;
    const KV zero = KNAME(set1)(0.0);
    const KL act = LDL(LB_FAST) != 0.0;
    const KV mdv = LDL(LB_MODE);
    const KL isG = act & (mdv == (double)INTEG_GAP);
    const KL isM = act & ((mdv == (double)INTEG_MESH_D) | (mdv == (double)INTEG_MESH_K));
    const KL isI = act & ((mdv == (double)INTEG_IMPACT_D) | (mdv == (double)INTEG_IMPACT_K));
    const KL back = (mdv == (double)INTEG_MESH_K) | (mdv == (double)INTEG_IMPACT_K);
    const int hasG = KNAME(any)(isG), hasM = KNAME(any)(isM), hasI = KNAME(any)(isI);
    const KL nopk = LDL(LB_NOPK) != 0.0, ring = act & (LDL(LB_RING) != 0.0);
    const int hasR = KNAME(any)(ring);
    const KL peaks = ~nopk;
    const int hasPk = KNAME(any)(act & peaks);
    const KV D = LDL(LB_D), xb = LDL(LB_XB), c = LDL(LB_C), negD = -D;
    const KV off = KNAME(sel)(back, D, negD);
    /* The episode's constants (impact lanes). */
    const KV lam = LDL(LB_LAM), cvc = LDL(LB_CVC), Lg = LDL(LB_LG), nn = LDL(LB_N);
    const KL clamped = LDL(LB_CLAMP) != 0.0, nocap = LDL(LB_NOCAP) != 0.0;
    const KL graded = LDL(LB_GRADED) != 0.0;
    const KV sg = KNAME(sel)(back, KNAME(set1)(-1.0), KNAME(set1)(1.0));
    const double *p109 = LV(LB_P109), *nnp = LV(LB_N);
    /* Carried from interval to interval. */
    KV x = LDL(LB_X), v = LDL(LB_V), pmax = LDL(LB_PMAX), pmin = LDL(LB_PMIN);
    KV fpk = LDL(LB_FPK), dmx = LDL(LB_DMX);
    KV d = LDL(LB_DD), dv = LDL(LB_DDV), dn = LDL(LB_DN), nd0 = LDL(LB_ND0);
    kb->l0 = l0;
    kb->hasG = hasG;
    kb->hasM = hasM;
    kb->hasI = hasI;
    kb->hasR = hasR;
    kb->hasPk = hasPk;
    kb->hasBK = KNAME(any)(act & back);
    kb->act = act;
    kb->isG = isG;
    kb->isM = isM;
    kb->isI = isI;
    kb->back = back;
    kb->ring = ring;
    kb->peaks = peaks;
    kb->clamped = clamped;
    kb->nocap = nocap;
    kb->graded = graded;
    kb->mdv = mdv;
    kb->D = D;
    kb->xb = xb;
    kb->c = c;
    kb->negD = negD;
    kb->off = off;
    kb->lam = lam;
    kb->cvc = cvc;
    kb->Lg = Lg;
    kb->nn = nn;
    kb->sg = sg;
    kb->x = x;
    kb->v = v;
    kb->pmax = pmax;
    kb->pmin = pmin;
    kb->fpk = fpk;
    kb->dmx = dmx;
    kb->d = d;
    kb->dv = dv;
    kb->dn = dn;
    kb->nd0 = nd0;
    kb->p109 = p109;
    kb->nnp = nnp;
    kb->evout = (KL)zero;
}

/* Interval i of the block: 1 when a lane needs the scalar code (the
 * lanes with an event, kb->evout, have not taken the interval).  It is one
 * function of about 250 lines on purpose: the three modes' steps, the
 * events and the extremes share the block's vectors, which the compiler
 * keeps in registers only while they stay inside one function body; the
 * parts would pass them through memory at every interval. */
static inline __attribute__((always_inline)) int
KNAME(step)(integ_batch *b, integ_lane *L, KNAME(blk) *kb, int i, const int cG, const int cIm,
            const int cBK, const int cPK, const int cR)
{
    const size_t cap = (size_t)b->cap;
    const int l0 = kb->l0;
    const unsigned uni = b->uni;
    double *lv = b->lv;
    const KV zero = KNAME(set1)(0.0);
    /* c*: 0 when the variant has no such lane (the code is left out). */
    const int hasG = cG && kb->hasG;
    const int hasM = kb->hasM;
    const int hasI = cIm && kb->hasI;
    const int hasR = cR && kb->hasR;
    const int hasPk = cPK && kb->hasPk;
    const int hasBK = cBK && kb->hasBK;
    const KL act = kb->act;
    const KL isG = kb->isG;
    const KL isM = kb->isM;
    const KL isI = kb->isI;
    const KL back = kb->back;
    const KL ring = kb->ring;
    const KL peaks = kb->peaks;
    const KL clamped = kb->clamped;
    const KL nocap = kb->nocap;
    const KL graded = kb->graded;
    const KV mdv = kb->mdv;
    const KV D = kb->D;
    const KV xb = kb->xb;
    const KV c = kb->c;
    const KV negD = kb->negD;
    const KV off = kb->off;
    const KV lam = kb->lam;
    const KV cvc = kb->cvc;
    const KV Lg = kb->Lg;
    const KV nn = kb->nn;
    const KV sg = kb->sg;
    const double *p109 = kb->p109, *nnp = kb->nnp;
    KV x = kb->x;
    KV v = kb->v;
    KV pmax = kb->pmax;
    KV pmin = kb->pmin;
    KV fpk = kb->fpk;
    KV dmx = kb->dmx;
    KV d = kb->d;
    KV dv = kb->dv;
    KV dn = kb->dn;
    KV nd0 = kb->nd0;
    (void)lv;
    const double *T0 = b->tab + (size_t)i * IB_NF * cap + (size_t)l0;
    const double *TU = b->tabu + (size_t)i * IB_NF;
    const KV h = LDT(IB_TH), h2 = LDT(IB_TH2), h6 = LDT(IB_TH6);
    const KV F0 = STG(0, 0), F1 = STG(1, 0), F2 = STG(2, 0);
    KV x1 = x, v1 = v, P = zero, kout = zero;
    KL ev = (KL)zero, turn = (KL)zero;
    /* What the lanes need by the scalar code: the grazing tests,
     * the extremes inside the step. */
    KL mext = (KL)zero, icand = (KL)zero, idext = (KL)zero;
    KV ga1 = zero, gae = zero, mP0 = zero, mm0 = zero, mm1 = zero;
    KV iB0 = zero, iB1 = zero, im0 = zero, im1 = zero;
    KV d1 = d, dv1 = dv, dn1 = dn, nd1 = nd0;
    if (hasG) {
        /* x'' = F(u): RK4 reduces to quadrature. */
        const KV xg = x + h * v + h * h6 * (F0 + 2.0 * F1);
        const KV vg = v + h6 * (F0 + 4.0 * F1 + F2);
        const KL evg = (xg > D) | (xg < negD) | ~((xg <= xb) & (xg >= -xb));
        turn |= isG & ~evg & (v * vg < 0.0);
        x1 = KNAME(sel)(isG, xg, x1);
        v1 = KNAME(sel)(isG, vg, v1);
        ev |= isG & evg;
        ga1 = KNAME(sel)(isG, F0, ga1);
        gae = KNAME(sel)(isG, F2, gae);
        kout = KNAME(sel)(isG, STG(2, 5), kout);
    }
    if (hasM) {
        const KV A0 = (hasBK ? KNAME(sel)(back, STG(0, 3), STG(0, 1)) : STG(0, 1));
        const KV A1 = (hasBK ? KNAME(sel)(back, STG(1, 3), STG(1, 1)) : STG(1, 1));
        const KV A2 = (hasBK ? KNAME(sel)(back, STG(2, 3), STG(2, 1)) : STG(2, 1));
        const KV B0 = (hasBK ? KNAME(sel)(back, STG(0, 4), STG(0, 2)) : STG(0, 2));
        const KV B1 = (hasBK ? KNAME(sel)(back, STG(1, 4), STG(1, 2)) : STG(1, 2));
        const KV B2 = (hasBK ? KNAME(sel)(back, STG(2, 4), STG(2, 2)) : STG(2, 2));
        const KV a1 = F0 - A0 * (x + off) - B0 * v;
        const KV xa = x + h2 * v, va = v + h2 * a1;
        const KV a2 = F1 - A1 * (xa + off) - B1 * va;
        const KV xq = x + h2 * va, vq = v + h2 * a2;
        const KV a3 = F1 - A1 * (xq + off) - B1 * vq;
        const KV xc = x + h * vq, vc = v + h * a3;
        const KV a4 = F2 - A2 * (xc + off) - B2 * vc;
        const KV xm = x + h6 * (v + 2.0 * (va + vq) + vc);
        const KV vm = v + h6 * (a1 + 2.0 * (a2 + a3) + a4);
        const KL evm = (hasBK ? (back & (xm > negD)) | (~back & (xm < D)) : xm < D)
                       | ~((xm <= xb) & (xm >= -xb));
        const KV ae = F2 - A2 * (xm + off) - B2 * vm;
        turn |= isM & ~evm & (v * vm < 0.0);
        const KV k0 = (hasBK ? KNAME(sel)(back, STG(0, 6), STG(0, 5)) : STG(0, 5));
        const KV k = (hasBK ? KNAME(sel)(back, STG(2, 6), STG(2, 5)) : STG(2, 5));
        const KV Pm = k * (xm + off) + c * vm;
        if (hasPk) {
            const KV dk = k - k0;
            mm0 = dk * (x + off) + h * (k0 * v + c * a1);
            mm1 = dk * (xm + off) + h * (k * vm + c * ae);
            mP0 = k0 * (x + off) + c * v;
            mext = isM & ~evm & peaks & (mm0 * mm1 < 0.0);
        }
        x1 = KNAME(sel)(isM, xm, x1);
        v1 = KNAME(sel)(isM, vm, v1);
        ev |= isM & evm;
        ga1 = KNAME(sel)(isM, a1, ga1);
        gae = KNAME(sel)(isM, ae, gae);
        P = KNAME(sel)(isM, Pm, P);
        kout = KNAME(sel)(isM, k, kout);
    }
    if (hasI) {
        const KV k0 = (hasBK ? KNAME(sel)(back, STG(0, 6), STG(0, 5)) : STG(0, 5));
        const KV k1 = (hasBK ? KNAME(sel)(back, STG(1, 6), STG(1, 5)) : STG(1, 5));
        const KV k2 = (hasBK ? KNAME(sel)(back, STG(2, 6), STG(2, 5)) : STG(2, 5));
        const KV g0 = (hasBK ? KNAME(sel)(back, STG(0, 8), STG(0, 7)) : STG(0, 7));
        const KV g1 = (hasBK ? KNAME(sel)(back, STG(1, 8), STG(1, 7)) : STG(1, 7));
        const KV g2 = (hasBK ? KNAME(sel)(back, STG(2, 8), STG(2, 7)) : STG(2, 7));
        iB0 = KNAME(bracket)(clamped, k0, lam, cvc, d, dv, dn);
        const KV a1 = sg * F0 - g0 * iB0;
        KL evi = graded & (dv < 0.0) & (d + (Lg + h) * (dv + 0.5 * (Lg + h) * a1) < 0.0);
        const KV da = d + h2 * dv, va = dv + h2 * a1;
        const KV a2 = sg * F1
                      - g1 * KNAME(bracket)(clamped, k1, lam, cvc, da, va,
                                            KNAME(pown)(isI, da, p109, nnp));
        const KV dq = d + h2 * va, vq = dv + h2 * a2;
        const KV a3 = sg * F1
                      - g1 * KNAME(bracket)(clamped, k1, lam, cvc, dq, vq,
                                            KNAME(pown)(isI, dq, p109, nnp));
        const KV dc = d + h * vq, vc = dv + h * a3;
        const KV a4 = sg * F2
                      - g2 * KNAME(bracket)(clamped, k2, lam, cvc, dc, vc,
                                            KNAME(pown)(isI, dc, p109, nnp));
        const KV di = d + h6 * (dv + 2.0 * (va + vq) + vc);
        const KV dvi = dv + h6 * (a1 + 2.0 * (a2 + a3) + a4);
        const KV xi1 = KNAME(sel)(back, negD - di, D + di), vi1 = sg * dvi;
        evi |= ~(di >= 0.0) | (~nocap & (dv <= 0.0) & (dvi > 0.0))
               | ~((xi1 <= xb) & (xi1 >= -xb));
        /* The bracket itself, clamp or not, decides the clamp event. */
        const KV dni = KNAME(pown)(isI & ~evi, di, p109, nnp);
        iB1 = (k2 + lam * dvi) * dni + cvc * dvi;
        evi |= (clamped & (iB1 > 0.0)) | (~clamped & (iB1 < 0.0));
        const KV ae = sg * F2 - g2 * KNAME(sel)(clamped, zero, iB1);
        /* Without capture a turn of d may hide a bounce: a grazing test
         * on d (the lanes' test below reads ga1, gae as d'' at the ends). */
        turn |= isI & ~evi & nocap & (dv < 0.0) & (dvi > 0.0);
        const KV Pi = KNAME(sel)(clamped, zero, sg * iB1);
        const KL pos1 = peaks & (di > 0.0);
        const KV ndi = KNAME(sel)(pos1, nn * dni / di, zero);
        if (hasPk) {
            const KV dk0 = 4.0 * k1 - 3.0 * k0 - k2, dk1 = k0 - 4.0 * k1 + 3.0 * k2;
            im0 = dk0 * dn + h * ((k0 + lam * dv) * nd0 * dv + (lam * dn + cvc) * a1);
            im1 = dk1 * dni + h * ((k2 + lam * dvi) * ndi * dvi + (lam * dni + cvc) * ae);
            icand = isI & ~evi & ~clamped & peaks & (im0 * im1 < 0.0);
            idext = isI & ~evi & peaks & (dv > 0.0) & (dvi < 0.0);
        }
        x1 = KNAME(sel)(isI, xi1, x1);
        v1 = KNAME(sel)(isI, vi1, v1);
        ev |= isI & evi;
        ga1 = KNAME(sel)(isI, a1, ga1);
        gae = KNAME(sel)(isI, ae, gae);
        P = KNAME(sel)(isI, Pi, P);
        kout = KNAME(sel)(isI, k2, kout);
        d1 = di;
        dv1 = dvi;
        dn1 = dni;
        nd1 = ndi;
    }
    if (KNAME(any)(turn)) {
        /* The grazing tests of fast_run and fast_impact, lane by lane. */
        for (int j = 0; j < VW; j++) {
            if (!turn[j])
                continue;
            double t;
            if (isG[j])
                t = ig_graze_time(v[j] > 0.0 ? -1.0 : 1.0, v[j] > 0.0 ? D[j] : -D[j], x[j],
                                  v[j], ga1[j], x1[j], v1[j], gae[j], h[j]);
            else if (isM[j])
                t = ig_graze_time(back[j] ? -1.0 : 1.0, -off[j], x[j], v[j], ga1[j], x1[j],
                                  v1[j], gae[j], h[j]);
            else
                t = ig_graze_time(1.0, 0.0, d[j], dv[j], ga1[j], d1[j], dv1[j], gae[j], h[j]);
            if (t > 0.0)
                ev[j] = -1;
        }
        mext &= ~ev;
        icand &= ~ev;
        idext &= ~ev;
    }
    /* The commit: state, the run's d, extremes at the step end. */
    const KV xs = x, vs = v, ds = d, dvs = dv;
    const KL commit = act & ~ev, cI = commit & isI, hasP = commit & (isM | isI);
    x = KNAME(sel)(commit, x1, x);
    v = KNAME(sel)(commit, v1, v);
    if (hasI) {
        const KV aP = (KV)((KL)P & ~(KL)KNAME(set1)(-0.0));   /* fabs(P) */
        fpk = KNAME(sel)(cI & (aP > fpk), aP, fpk);
        dmx = KNAME(sel)(cI & (d1 > dmx), d1, dmx);
        d = KNAME(sel)(cI, d1, d);
        dv = KNAME(sel)(cI, dv1, dv);
        dn = KNAME(sel)(cI, dn1, dn);
        nd0 = KNAME(sel)(cI, nd1, nd0);
    }
    pmax = KNAME(sel)(hasP & (P > pmax), P, pmax);
    pmin = KNAME(sel)(hasP & (P < pmin), P, pmin);
    if (hasPk && KNAME(any)(mext | icand | idext)) {
        /* Extremes inside the step, lane by lane, after the step-end
         * values (the order of fast_run and fast_impact). */
        for (int j = 0; j < VW; j++) {
            if (mext[j]) {
                const double Pe = ig_herm_ext(mP0[j], mm0[j], P[j], mm1[j]);
                pmax[j] = Pe > pmax[j] ? Pe : pmax[j];
                pmin[j] = Pe < pmin[j] ? Pe : pmin[j];
            }
            if (icand[j]) {
                integ_lane *l = &L[l0 + j];
                const model *m = l->m;
                const gctx g = {m, &m->ivl[i], l->st, 0, 0, 2, NULL, NULL};
                const double ys[IG_DIM] = {xs[j], vs[j]};
                const double s = sg[j];
                const double Pe = ig_imp_peak(l->ws, &g, m->ivl[i].u0, h[j], ys,
                                              s * iB0[j], s * im0[j], s * iB1[j],
                                              s * im1[j]);
                fpk[j] = fabs(Pe) > fpk[j] ? fabs(Pe) : fpk[j];
                pmax[j] = Pe > pmax[j] ? Pe : pmax[j];
                pmin[j] = Pe < pmin[j] ? Pe : pmin[j];
            }
            if (idext[j]) {
                const double de = ig_herm_ext(ds[j], h[j] * dvs[j], d1[j], h[j] * dv1[j]);
                dmx[j] = de > dmx[j] ? de : dmx[j];
            }
        }
    }
    const KL tev = commit & (LDT(IB_TEV) != 0.0);
    const int stop = KNAME(any)((act & ev) | tev);
    if (hasR || stop) {
        /* Samples of the lanes with a ring; the lanes to hand back. */
        for (int j = 0; j < VW; j++) {
            if (ring[j] && commit[j]) {
                integ_lane *l = &L[l0 + j];
                const model_ivl *iv = &l->m->ivl[i];
                ring_put(l->ws->ring, b->tau0[l0 + j] + iv->u0 + iv->h, x[j], v[j], P[j],
                         kout[j], (int)mdv[j]);
            }
            if (tev[j])
                b->post[b->npost++] = l0 + j;
        }
    }
    kb->x = x;
    kb->v = v;
    kb->pmax = pmax;
    kb->pmin = pmin;
    kb->fpk = fpk;
    kb->dmx = dmx;
    kb->d = d;
    kb->dv = dv;
    kb->dn = dn;
    kb->nd0 = nd0;
    if (stop)
        kb->evout = act & ev;
    return stop;
}

/* The block's state back into the vectors. */
static inline __attribute__((always_inline)) void
KNAME(fini)(integ_batch *b, KNAME(blk) *kb)
{
    const size_t cap = (size_t)b->cap;
    const int l0 = kb->l0;
    double *lv = b->lv;
    KNAME(st)(LV(LB_X), kb->x);
    KNAME(st)(LV(LB_V), kb->v);
    KNAME(st)(LV(LB_PMAX), kb->pmax);
    KNAME(st)(LV(LB_PMIN), kb->pmin);
    KNAME(st)(LV(LB_FPK), kb->fpk);
    KNAME(st)(LV(LB_DMX), kb->dmx);
    KNAME(st)(LV(LB_DD), kb->d);
    KNAME(st)(LV(LB_DDV), kb->dv);
    KNAME(st)(LV(LB_DN), kb->dn);
    KNAME(st)(LV(LB_ND0), kb->nd0);
    KNAME(st)(LV(LB_EV), KNAME(sel)(kb->evout, KNAME(set1)(1.0), KNAME(set1)(0.0)));
}

/* The loop over the intervals for one variant (which kinds of lanes the
 * blocks may have: c* 0 leaves their code out). */
#define KNAME_LOOP(cG, cI, cBK, cPK, cR)                                              \
    do {                                                                                 \
        if (two) {                                                                       \
            for (; i < iend; i++) {                                                      \
                const int s0_ = KNAME(step)(b, L, &k0, i, cG, cI, cBK, cPK, cR);         \
                const int s1_ = KNAME(step)(b, L, &k1, i, cG, cI, cBK, cPK, cR);         \
                if (s0_ | s1_)                                                           \
                    break;                                                               \
            }                                                                            \
        } else {                                                                         \
            for (; i < iend; i++)                                                        \
                if (KNAME(step)(b, L, &k0, i, cG, cI, cBK, cPK, cR))                     \
                    break;                                                               \
        }                                                                                \
    } while (0)

/* Blocks l0 and (two: l0 + VW) from interval i up to iend, interleaved
 * (their steps are independent, so one's latency hides the other's).
 * Returns the interval at which they stopped (iend: they went through):
 * the lanes with an event there (LB_EV 1) have not taken it; every other
 * lane has, and those with a time event at its end are in b->post.  Lanes
 * that are not LB_FAST stay as they are.  The common blocks (drive mesh
 * and gap only, without extremes or samples) take a loop without the
 * code of the others. */
static int
KNAME(run)(integ_batch *b, integ_lane *L, int l0, int two, int i, int iend)
{
    KNAME(blk) k0, k1;
    KNAME(init)(b, l0, &k0);
    int anyI = k0.hasI, anyBK = k0.hasBK, anyPk = k0.hasPk, anyR = k0.hasR;
    if (two) {
        KNAME(init)(b, l0 + VW, &k1);
        anyI |= k1.hasI;
        anyBK |= k1.hasBK;
        anyPk |= k1.hasPk;
        anyR |= k1.hasR;
    } else {
        k1 = k0;
    }
    /* A point's transient (no extremes, no samples) and its kept periods
     * (both), without impacts, with or without the back side; a transient
     * with impacts; the rest. */
    const int keep = anyPk || anyR;
    if (!anyI && !anyBK && !keep)
        KNAME_LOOP(1, 0, 0, 0, 0);
    else if (!anyI && !keep)
        KNAME_LOOP(1, 0, 1, 0, 0);
    else if (!anyI && !anyBK)
        KNAME_LOOP(1, 0, 0, 1, 1);
    else if (!anyI)
        KNAME_LOOP(1, 0, 1, 1, 1);
    else if (!keep)
        KNAME_LOOP(1, 1, 1, 0, 0);
    else
        KNAME_LOOP(1, 1, 1, 1, 1);
    if (two)
        KNAME(fini)(b, &k1);
    KNAME(fini)(b, &k0);
    return i;
}
#undef KNAME_LOOP

/* integ_batch_pow109 by this kernel's pown. */
static void
KNAME(pow109_n)(const double *d, double *out, int n)
{
    double one[VW], nn[VW], dd[VW];
    for (int j = 0; j < VW; j++) {
        one[j] = 1.0;
        nn[j] = SD_N109;
    }
    const KL all = (KL)KNAME(set1)(0.0) == 0;
    for (int k0 = 0; k0 < n; k0 += VW) {
        const int w = n - k0 < VW ? n - k0 : VW;
        for (int j = 0; j < VW; j++)
            dd[j] = j < w ? d[k0 + j] : 0.0;
        const KV r = KNAME(pown)(all, KNAME(ld)(dd), one, nn);
        for (int j = 0; j < w; j++)
            out[k0 + j] = r[j];
    }
}

#undef LV
#undef LDL
#undef LDT
#undef STG
#undef KV
#undef KL
