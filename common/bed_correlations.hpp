#pragma once
// The packed- and fluidized-bed correlations a run is drawn against (docs/reference.md,
// "Correlations"): Ergun's pressure drop of a packed bed, Dixon's porosity of a packing poured in a
// column, and Richardson & Zaki's expansion with Garside & Al-Dibouni's exponent and the wall's
// correction to the intercept. The plots take them
// from here (`coflux eval`), so each is written once.

namespace coflux {

// Ergun: -dp/dz = 150 mu (1 - eps)^2 U / (eps^3 d^2) + 1.75 rho_f (1 - eps) U^2 / (eps^3 d) for a
// packed bed of porosity eps at superficial velocity U, Pa/m.
double ergun_pressure_gradient(double porosity, double u, double diameter, double fluid_density,
                               double viscosity);

// Kozeny-Carman: -dp/dz = 180 mu (1 - eps)^2 U / (eps^3 d^2), the viscous limit of a packed bed
// (Ergun's first term with 180 for 150), Pa/m.
double kozeny_carman_pressure_gradient(double porosity, double u, double diameter,
                                       double viscosity);

// The superficial velocity at which `gradient`(U) carries a packed bed's buoyant weight per
// volume, (1 - eps)(rho_p - rho_f) g: the packed line's v_mf at porosity eps, m/s.
double ergun_min_fluidization_velocity(double porosity, double diameter, double particle_density,
                                       double fluid_density, double viscosity, double gravity);
double kozeny_carman_min_fluidization_velocity(double porosity, double diameter,
                                               double particle_density, double fluid_density,
                                               double viscosity, double gravity);

// Dixon's mean porosity of spheres poured at random into a column of diameter D, the wall's
// looser layer included: eps = 0.4 + 0.05 (d / D) + 0.412 (d / D)^2, for d / D <= 0.5.
double poured_packing_porosity(double diameter, double column_diameter);

// Garside & Al-Dibouni: (5.1 - n) / (n - 2.7) = 0.1 Re_t^0.9, solved for n; Re_t = rho_f d v_t /
// mu.
double richardson_zaki_exponent(double terminal_reynolds);

// Richardson & Zaki's intercept v_i: log10 v_i = log10 v_t - d / D in a column of diameter D
// (D <= 0: no wall, v_i = v_t). U = v_i eps^n.
double richardson_zaki_intercept(double terminal_velocity, double diameter, double column_diameter);

// The standard drag curve of Clift, Grace & Weber for a sphere, C_D = F / (rho_f U^2 pi d^2 / 8) at
// Re = rho_f U d / mu, in its four ranges from 0.01 to 12000 (docs/reference.md, "Single fixed
// sphere"); NaN outside them. Each range begins at its lower bound: the curve is not continuous
// there (at Re 20 the first range gives 2.715, the second 2.735).
double standard_drag_coefficient(double reynolds);

}  // namespace coflux
