// ringpatch/config/parameter_table.hpp — every parameter key, once: section, key, type, default,
// unit, range or choices, help. Expanded into the schema (schema.cpp: TOML, --set, validate,
// docs/parameters.md, /RunParameters), the typed Settings and the Key names (settings.hpp).
#pragma once

#include <limits>

#include "ringpatch/config/choices.hpp"
#include "ringpatch/core/constants.hpp"

namespace ringpatch::config {

// Words of the table's ranges: the lower bound is allowed (inclusive) or not (exclusive).
inline constexpr double inf = std::numeric_limits<double>::infinity();
inline constexpr bool inclusive = false, exclusive = true;

}  // namespace ringpatch::config

// One macro per section, one entry per key, in the documented order. Entries:
//   REAL(section, key, default, unit, min, max, inclusive|exclusive, help)
//   OPTIONAL_REAL(section, key, unit, min, max, inclusive|exclusive, help)   (no default)
//   INTEGER(section, key, default, unit, min, max, help)
//   BOOLEAN(section, key, default, help)
//   TEXT(section, key, default, help), OPTIONAL_TEXT(section, key, help)      (no default)
//   CHOICE(section, key, Enum, default enumerator, help)   (words in choices.hpp)
#define RINGPATCH_KEYS_scene(REAL, OPTIONAL_REAL, INTEGER, BOOLEAN, TEXT, OPTIONAL_TEXT, CHOICE) \
  CHOICE(scene, frame, Frame, patch,                                                             \
         "Reference frame: the rotating sliding patch with Hill's equations (Perrine (2011) "    \
         "eq. (1.1)), an inertial frame with no boundaries, or a periodic box without Hill "     \
         "terms.")                                                                               \
  REAL(scene, central_gm, constants::saturn_gm, "m^3/s^2", 0, inf, exclusive,                    \
       "G times the mass of the central planet (default Saturn).")                               \
  REAL(scene, orbit_radius, 1.3653e8, "m", 0, inf, exclusive,                                    \
       "Orbital radius a of the patch centre; Omega = sqrt(central_gm / a^3) (default: A ring, " \
       "Perrine (2011) §3.1).")

#define RINGPATCH_KEYS_patch(REAL, OPTIONAL_REAL, INTEGER, BOOLEAN, TEXT, OPTIONAL_TEXT, CHOICE)  \
  REAL(patch, lx, 350.0, "m", 0, inf, exclusive,                                                  \
       "Radial width of the patch (Perrine (2011) §3.1: about 4 lambda_crit in the A ring).")     \
  REAL(patch, ly, 880.0, "m", 0, inf, exclusive,                                                  \
       "Azimuthal length of the patch (about 10 lambda_crit in the A ring).")                     \
  INTEGER(                                                                                        \
      patch, replicas, 3, "", 0, 3,                                                               \
      "Rings of sheared ghost patches around the patch for gravity (Perrine (2011) Fig. 1.1).")   \
  CHOICE(patch, azimuthal_wrap, AzimuthalWrap, periodic,                                          \
         "What a free particle leaving azimuthally becomes: its periodic image, or (\"random\", " \
         "Perrine (2011) §5.1.1) a fresh one at its guiding centre with a random epicycle of "   \
         "the equilibrium dispersion, erasing a moonlet's perturbation.")                         \
  REAL(patch, wrap_sigma_x, 0.0, "m/s", 0, inf, inclusive,                                        \
       "Random wrap: radial velocity dispersion of re-entering particles.")                       \
  REAL(patch, wrap_sigma_y, 0.0, "m/s", 0, inf, inclusive,                                        \
       "Random wrap: azimuthal velocity dispersion (relative to the shear).")                     \
  REAL(patch, wrap_sigma_z, 0.0, "m/s", 0, inf, inclusive,                                        \
       "Random wrap: vertical velocity dispersion (heights then scatter by sigma_z / Omega).")    \
  TEXT(patch, wrap_dispersion_from, "",                                                           \
       "Random wrap: a snapshot of an equilibrated unperturbed run whose measured dispersion "    \
       "replaces wrap_sigma_x/y/z (as Perrine (2011) §5.1.1 did).")                               \
  REAL(patch, wrap_strip_min, 0.0, "m", 0, inf, inclusive,                                        \
       "Random wrap only for guiding centres with |x| at least this (strips: e.g. a gap's "       \
       "edges).")                                                                                 \
  REAL(patch, wrap_strip_max, inf, "m", 0, inf, inclusive,                                        \
       "Random wrap only for guiding centres with |x| below this.")

#define RINGPATCH_KEYS_initial(REAL, OPTIONAL_REAL, INTEGER, BOOLEAN, TEXT, OPTIONAL_TEXT, CHOICE) \
  CHOICE(initial, source, InitialSource, random,                                                   \
         "Where the initial particles come from: generated as in Perrine (2011) §3.1, or read "   \
         "from an HDF5 file in the snapshot layout.")                                              \
  OPTIONAL_TEXT(initial, file,                                                                     \
                "Initial-condition file (HDF5 snapshot layout) when initial.source = \"file\".")   \
  REAL(initial, gap_half_width, 0.0, "m", 0, inf, inclusive,                                       \
       "Random rings: leave |x| below this empty, a moonlet's gap (Perrine (2011) §5.1); "        \
       "surface_density is then the ring's outside it.")                                           \
  REAL(initial, surface_density, 500.0, "kg/m^2", 0, inf, exclusive,                               \
       "Surface mass density Sigma; the particle count is Sigma * lx * ly / <m>.")                 \
  REAL(initial, radius, 1.0, "m", 0, inf, exclusive,                                               \
       "Radius of a monodisperse population. Do not combine with radius_min/radius_max.")          \
  OPTIONAL_REAL(initial, radius_min, "m", 0, inf, exclusive,                                       \
                "Smallest radius of a polydisperse population (with radius_max and size_slope).")  \
  OPTIONAL_REAL(initial, radius_max, "m", 0, inf, exclusive,                                       \
                "Largest radius of a polydisperse population.")                                    \
  REAL(initial, size_slope, -3.0, "", -inf, inf, inclusive,                                        \
       "Exponent of the differential size distribution n(R) ~ R^size_slope.")                      \
  REAL(initial, density, 500.0, "kg/m^3", 0, inf, exclusive,                                       \
       "Internal density of the particles (Perrine (2011): 0.5 g/cm^3, porous ice).")              \
  REAL(initial, thickness, 20.0, "m", 0, inf, exclusive,                                           \
       "Thickness of the uniform vertical slab the particles start in.")                           \
  INTEGER(initial, seed, 1, "", 0, 9.2e18,                                                         \
          "Seed of the initial-condition generator; the same seed gives the same particles on "    \
          "any rank count.")

#define RINGPATCH_KEYS_run(REAL, OPTIONAL_REAL, INTEGER, BOOLEAN, TEXT, OPTIONAL_TEXT, CHOICE) \
  REAL(run, dt, 5.0, "s", 0, inf, exclusive, "Time step (Perrine (2011) §3.1: about 5 s).")    \
  REAL(run, orbits, 1.0, "orbits", 0, inf, inclusive,                                          \
       "Length of the run in orbital periods 2 pi / Omega (0 writes only the initial "         \
       "snapshot). Do not combine with run.t_end.")                                            \
  OPTIONAL_REAL(run, t_end, "s", 0, inf, inclusive,                                            \
                "End time of the run in seconds, instead of run.orbits.")                      \
  REAL(run, max_wall_seconds, inf, "s", 0, inf, exclusive,                                     \
       "Wall-clock budget: when it is used up, every rank writes a checkpoint and the run "    \
       "exits with code 75 so a job script can resubmit.")

#define RINGPATCH_KEYS_gravity(REAL, OPTIONAL_REAL, INTEGER, BOOLEAN, TEXT, OPTIONAL_TEXT, CHOICE) \
  BOOLEAN(gravity, enabled, false,                                                                 \
          "Self-gravity by the parallel k-d tree with sheared replicas (Perrine (2011) §2.1).")    \
  REAL(gravity, theta, 0.5, "rad", 0, 1, inclusive,                                                \
       "Tree opening angle (Perrine (2011) §3.1: 0.5).")                                           \
  REAL(gravity, softening, 0.0, "m", 0, inf, inclusive, "Plummer softening length.")               \
  INTEGER(gravity, multipole_order, 4, "", 2, 4,                                                   \
          "Highest multipole of tree cells: 2 quadrupole, 3 octupole, 4 hexadecapole.")            \
  INTEGER(gravity, bucket_size, 48, "", 1, 4096,                                                   \
          "Most particles in a leaf of the tree (they share one interaction list).")               \
  CHOICE(gravity, precision, GravityPrecision, single_precision,                                   \
         "Arithmetic of the force kernels: double, or float (8 vector lanes, positions relative "  \
         "to each bucket's centre, sums in double; about 1e-6 relative error per interaction).")   \
  REAL(gravity, accuracy, 0.0, "", 0, inf, inclusive,                                              \
       "Relative force-error target of the opening test: a cell is used when its multipole "       \
       "error bound is at most accuracy times the bucket's field (theta then caps b_max / d; "     \
       "0: theta alone).")

#define RINGPATCH_KEYS_collisions(REAL, OPTIONAL_REAL, INTEGER, BOOLEAN, TEXT, OPTIONAL_TEXT,   \
                                  CHOICE)                                                       \
  BOOLEAN(collisions, enabled, false,                                                           \
          "Hard-sphere collisions predicted during the drift (Perrine (2011) §2.1).")           \
  CHOICE(collisions, restitution, RestitutionLaw, borderies,                                    \
         "Normal coefficient of restitution law (Perrine (2011) eq. (3.1) is \"borderies\").")  \
  REAL(collisions, eps_n, 0.5, "", 0, 1, inclusive, "Normal restitution for the constant law.") \
  REAL(collisions, v_star, 1.0e-5, "m/s", 0, inf, exclusive,                                    \
       "Velocity scale v* of the Borderies et al. (1984) law (Perrine (2011): 0.001 cm/s).")    \
  REAL(collisions, restitution_floor, 0.0, "", 0, 1, inclusive,                                 \
       "No restitution law returns less than this.")                                            \
  REAL(collisions, eps_t, 1.0, "", -1, 1, inclusive,                                            \
       "Tangential restitution (1 = smooth, no surface friction; -1 = perfectly rough).")       \
  CHOICE(collisions, overlap, OverlapStrategy, repel,                                           \
         "How overlapping pairs are handled (Perrine (2011) §2.3.6).")                          \
  REAL(collisions, repel_factor, 1.0, "", 0, inf, inclusive,                                    \
       "Repulsion of overlap = \"repel\": relative acceleration at full overlap in units of "   \
       "the pair's contact gravity G (m1 + m2) / (R1 + R2)^2; linear in the depth.")            \
  REAL(collisions, search_margin, 0.5, "radii", 0, inf, inclusive,                              \
       "Envelope of a particle's drift beyond its swept sphere, in radii: wider envelopes "     \
       "bring more ghosts, narrower ones more re-done drifts (never a missed collision).")

#define RINGPATCH_KEYS_aggregates(REAL, OPTIONAL_REAL, INTEGER, BOOLEAN, TEXT, OPTIONAL_TEXT,    \
                                  CHOICE)                                                        \
  BOOLEAN(aggregates, enabled, false,                                                            \
          "Cohesive rigid aggregates: impacts stick, bounce or break (Perrine (2011) §2.2).")    \
  CHOICE(aggregates, model, AggregateModel, ringpatch,                                           \
         "Which set of aggregate choices the keys marked (model) default to: this code's own "   \
         "(\"ringpatch\") or the dissertation's (\"perrine2011\", Perrine (2011) §2.2-§3.1). " \
         "A marked key given explicitly overrides the model (docs/physics.md).")                 \
  REAL(aggregates, merge_limit, 0.5, "limit_units", 0, inf, inclusive,                           \
       "Impacts slower than this stick (Perrine (2011) §2.2; fiducial 0.5 v_esc).")              \
  REAL(aggregates, frag_limit, 1.0, "limit_units", 0, inf, inclusive,                            \
       "Impacts faster than this liberate the impacted particle (fiducial 1 or 2 v_esc).")       \
  CHOICE(aggregates, limit_units, LimitUnits, v_esc,                                             \
         "(model) Units of merge_limit and frag_limit: each pair's own mutual escape speed, "    \
         "m/s, or \"v_esc_fiducial\", one fixed speed for every pair: the escape speed "         \
         "sqrt(2 G m / R) of a particle of initial.radius and initial.density (0.529 mm/s for "  \
         "1 m at 500 kg/m^3; Perrine (2011) §3.1 fixed limits, 1 v_esc = 0.53 mm/s). "          \
         "ringpatch: v_esc; perrine2011: v_esc_fiducial.")                                       \
  CHOICE(aggregates, impact_speed, ImpactSpeed, total,                                           \
         "(model) Speed compared with merge_limit and frag_limit: the full relative speed of "   \
         "the two particles' centres (grazing shear encounters do not stick, Perrine (2011) "    \
         "§4.5) or only its component along the line of centres. Both models: total.")           \
  CHOICE(aggregates, pair_decisions, PairDecisions, once_per_step,                               \
         "(model) Which contacts of a pair the limits decide: the first of the step (later "     \
         "ones bounce) or every contact as it comes (Perrine (2011) §2.2). ringpatch: "         \
         "once_per_step; perrine2011: every_contact.")                                           \
  CHOICE(aggregates, remainder, Remainder, connected_pieces,                                     \
         "(model) What is left of a body when members are liberated (impact or stress): its "    \
         "connected pieces, or one rigid body holes and all (Perrine (2011) §2.2: bodies "      \
         "cannot split). ringpatch: connected_pieces; perrine2011: one_body.")                   \
  REAL(aggregates, strength_tensile, 100.0, "Pa", 0, inf, inclusive,                             \
       "Tensile bond strength (parameter strength, beta = 2; inf = unbreakable).")               \
  REAL(aggregates, strength_shear, 100.0, "Pa", 0, inf, inclusive,                               \
       "Shear bond strength (inf = unbreakable).")                                               \
  REAL(aggregates, strength_exponent, 0.0, "", -inf, inf, inclusive,                             \
       "Exponent of a size scaling of the strength (0 = none).")                                 \
  CHOICE(aggregates, prediction, Prediction, quadratic,                                          \
         "Order of the collision-time polynomial for members of rotating aggregates.")           \
  BOOLEAN(aggregates, refine_contacts, true,                                                     \
          "Revise predicted contact times of aggregates on their exact paths (Perrine (2011) "   \
          "§2.3.6 footnote 5): fewer overlaps.")                                                 \
  REAL(aggregates, rotation_tolerance, 1e-10, "rad", 0, inf, exclusive,                          \
       "Error per step of the adaptive Runge-Kutta for Euler's equations (rotation angle and "   \
       "attitude entries).")

#define RINGPATCH_KEYS_perturber(REAL, OPTIONAL_REAL, INTEGER, BOOLEAN, TEXT, OPTIONAL_TEXT,     \
                                 CHOICE)                                                         \
  BOOLEAN(perturber, enabled, false,                                                             \
          "External perturber (Perrine (2011) §5.1.1): a mass on its own epicycle through the " \
          "patch, gravity only (not replicated, no collisions, no back-reaction; patch frame).") \
  REAL(perturber, mass, 0.0, "kg", 0, inf, inclusive, "Mass of the perturber.")                  \
  REAL(perturber, x, 0.0, "m", -inf, inf, inclusive, "Radial guiding centre at t = 0.")          \
  REAL(perturber, y, 0.0, "m", -inf, inf, inclusive, "Azimuthal guiding centre at t = 0.")       \
  REAL(perturber, eccentricity, 0.0, "", 0, 1, inclusive, "Orbital eccentricity.")               \
  REAL(perturber, inclination, 0.0, "rad", 0, constants::pi, inclusive, "Orbital inclination.")  \
  REAL(perturber, phase, 0.0, "rad", -inf, inf, inclusive,                                       \
       "Epicyclic phase at t = 0 (0: at pericentre, x = x0 - a e; also the vertical phase).")    \
  REAL(perturber, radius, 0.0, "m", 0, inf, inclusive,                                           \
       "Inside this distance the perturber pulls as a uniform sphere (0: a point mass).")

#define RINGPATCH_KEYS_output(REAL, OPTIONAL_REAL, INTEGER, BOOLEAN, TEXT, OPTIONAL_TEXT, CHOICE) \
  TEXT(output, dir, "out", "Output directory (the command line's --output overrides it).")        \
  REAL(output, snapshot_every, 0.0, "s", 0, inf, inclusive,                                       \
       "Interval between snapshots (0: only the initial and the final state); shortened at a "    \
       "restart, it holds from the restart on.")                                                  \
  REAL(output, checkpoint_every, 0.0, "s", 0, inf, inclusive,                                     \
       "Interval between checkpoints (0: only at the end and when stopped); shortened at a "      \
       "restart, it holds from the restart on.")                                                  \
  INTEGER(output, keep_checkpoints, 0, "", 0, 9.2e18,                                             \
          "How many of the newest checkpoints to keep in the output directory (0 keeps all); "    \
          "older ones are deleted after a newer one is written whole.")                           \
  INTEGER(output, log_every, 100, "steps", 1, 9.2e18,                                             \
          "Rank 0 prints a progress line every this many steps.")                                 \
  BOOLEAN(output, accelerations, false,                                                           \
          "Add self-gravity accelerations to snapshots (with gravity).")                          \
  BOOLEAN(output, collision_log, false, "Write a log of every collision (with collisions).")

// clang-format off
#define RINGPATCH_SECTIONS(SECTION) \
  SECTION(scene) \
  SECTION(patch) \
  SECTION(initial) \
  SECTION(run) \
  SECTION(gravity) \
  SECTION(collisions) \
  SECTION(aggregates) \
  SECTION(perturber) \
  SECTION(output)

// Every key of every section, in order.
#define RINGPATCH_PARAMETERS(R, OR, I, B, T, OT, C) \
  RINGPATCH_KEYS_scene(R, OR, I, B, T, OT, C) \
  RINGPATCH_KEYS_patch(R, OR, I, B, T, OT, C) \
  RINGPATCH_KEYS_initial(R, OR, I, B, T, OT, C) \
  RINGPATCH_KEYS_run(R, OR, I, B, T, OT, C) \
  RINGPATCH_KEYS_gravity(R, OR, I, B, T, OT, C) \
  RINGPATCH_KEYS_collisions(R, OR, I, B, T, OT, C) \
  RINGPATCH_KEYS_aggregates(R, OR, I, B, T, OT, C) \
  RINGPATCH_KEYS_perturber(R, OR, I, B, T, OT, C) \
  RINGPATCH_KEYS_output(R, OR, I, B, T, OT, C)
// clang-format on
