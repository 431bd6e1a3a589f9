/*
 * operating.h - the gear pair at its operating point: from a pinion speed
 * in rpm, a torque in N m, a backlash and a static transmission error in
 * um to the dimensionless (omega, Fm, eps) of the model, and back
 * (MODEL.md 6.7).
 *
 * With n_p the pinion speed and Omega_p = 2 pi n_p/60:
 *     omega = z_p Omega_p / w_n,   w_n = sqrt(k_av/m_e)
 *     Fm    = (T_p/rb_p) / (k_av D_c),   D_c = backlash/2
 *     eps   = e_a / D_c
 *     xi    = C / (c_xi m_e w_n)   (the model's term c_xi xi x' is C x')
 * with T_p the torque (or power/Omega_p when torque is derived), e_a the
 * amplitude of the static transmission error and C the mesh damping.  k_av and m_e come from the
 * mesh tables (mesh_build_stiffness), so every gear parameter, the
 * coupling and the inertias (given or solid) reach omega through them.
 */
#ifndef SD_OPERATING_H
#define SD_OPERATING_H

#include "sd.h"
#include "params.h"
#include "geometry.h"
#include "mesh.h"

/* The pinion torque T_p, N m: torque, or power/Omega_p when derived. */
double op_torque(const sd_params *p);

/* omega of pinion speed n_p (rpm), and n_p of omega, for w_n (rad/s). */
double op_omega_of_speed(const geom_pair *g, double omega_n, double rpm);
double op_speed_of_omega(const geom_pair *g, double omega_n, double omega);
/* Fm of pinion torque T (N m), and T of Fm, for k_av (N/m) and D_c (m). */
double op_Fm_of_torque(const geom_pair *g, double k_av, double D_c, double T);
double op_torque_of_Fm(const geom_pair *g, double k_av, double D_c, double Fm);

/* Under mapping operating, set p->omega from the speed, p->Fm from the
 * torque, p->eps from static_te and p->xi from mesh_damping (each when
 * given; otherwise it stays), for
 * the tables t of p; the other parameters stay.  Under mapping
 * dimensionless, nothing.  SD_EPOINT (p unchanged) without a backlash or
 * tables, or when a value falls outside its parameter's range. */
int op_resolve(sd_params *p, const geom_pair *g, const mesh_tables *t, sd_err *err);
/* A dimensionless force pbar (a peak mesh force) of a point with
 * parameters p (already resolved) in newtons, pbar k_av D_c, and as the
 * dynamic factor K_v = pbar/Fm (the static mesh force is Fm k_av D_c);
 * NaN where p has no backlash or no load. */
double op_force_N(const sd_params *p, const mesh_tables *t, double pbar);
double op_kv(const sd_params *p, double pbar);
/* A dimensionless length (a displacement x-bar, a dynamic transmission
 * error) in metres: x D_c; NaN without a backlash. */
double op_length_m(const sd_params *p, double x);
/* Real time: a dimensionless angular frequency wbar (per unit tau, tau =
 * w_n t) in Hz, wbar w_n/(2 pi); and a count per forcing period (of
 * p->omega, resolved) per second, n omega w_n/(2 pi).  NaN without tables. */
double op_hz(const mesh_tables *t, double wbar);
double op_rate_per_s(const sd_params *p, const mesh_tables *t, double per_period);
/* 1 when d is one of the values op_resolve sets under p's mapping (omega,
 * Fm, eps when static_te is given, xi when mesh_damping is): a result, not
 * an input, there. */
int op_follows(const sd_params *p, const param_desc *d);
/* 1 when d reaches the model only through op_resolve, under mapping
 * operating (static_te: eps; mesh_damping: xi). */
int op_sets_model(const param_desc *d);
/* What to set or sweep instead of d, which follows: "speed" for omega,
 * "torque or power" for Fm, "static_te" for eps, "mesh_damping" for xi. */
const char *op_input_of(const param_desc *d);

#endif /* SD_OPERATING_H */
