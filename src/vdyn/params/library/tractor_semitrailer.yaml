# 6x4 tractor with a loaded 3-axle semitrailer (40 t class).
# Source: illustrative values of the class chosen by the vdyn developers: tractor 7.5 t, 4.1 m wheelbase to
# the tandem centre, fifth wheel 0.3 m ahead of it; semitrailer 30 t loaded, kingpin 5.2 m ahead of its CG,
# 7.7 m from the kingpin to the tridem centre, 1.31 m axle spread; cornering stiffness about 190 kN/rad per
# steer tire, 110 kN/rad per drive tire (duals), 175 kN/rad per trailer tire (wide singles). Not a specific
# product. Roll data: steel-sprung tractor axles, air-sprung trailer axles, a fifth-wheel roll coupling of
# 3 MN m/rad, axle lateral stiffness (suspension and tires in series) 1.5-2 MN/m: typical values of the class.
name: Tractor-semitrailer 6x4 + 3-axle
description: Five-axle tractor-semitrailer, loaded
source: illustrative values of the class (vdyn developers)
units:
  - name: tractor
    kind: tractor
    mass: 7500
    yaw_inertia: 30000
    cg_height: 1.0
    roll_inertia: 4000      # kg m^2, tractor sprung mass about its CG
    steering_ratio: 22
    axles:
      - {name: steer, x: 1.3, cornering_stiffness: 380000, steer: 1.0, track: 2.05, unsprung_mass: 700,
         wheel_radius: 0.52, roll_stiffness: 400000, roll_damping: 20000, roll_centre_height: 0.55,
         lateral_stiffness: 1500000}
      - {name: drive 1, x: -2.15, cornering_stiffness: 440000, track: 1.85, tires_per_side: 2, unsprung_mass: 1100,
         wheel_radius: 0.5, roll_stiffness: 800000, roll_damping: 30000, roll_centre_height: 0.75,
         lateral_stiffness: 2000000}
      - {name: drive 2, x: -3.45, cornering_stiffness: 440000, track: 1.85, tires_per_side: 2, unsprung_mass: 1100,
         wheel_radius: 0.5, roll_stiffness: 800000, roll_damping: 30000, roll_centre_height: 0.75,
         lateral_stiffness: 2000000}
  - name: semitrailer
    kind: semitrailer
    mass: 30000
    yaw_inertia: 500000
    cg_height: 1.9
    roll_inertia: 40000     # kg m^2, loaded semitrailer about its CG
    axles:
      - {name: trailer 1, x: -1.19, cornering_stiffness: 350000, track: 2.04, unsprung_mass: 700, wheel_radius: 0.5,
         roll_stiffness: 700000, roll_damping: 30000, roll_centre_height: 0.6,
         lateral_stiffness: 1800000}
      - {name: trailer 2, x: -2.5, cornering_stiffness: 350000, track: 2.04, unsprung_mass: 700, wheel_radius: 0.5,
         roll_stiffness: 700000, roll_damping: 30000, roll_centre_height: 0.6,
         lateral_stiffness: 1800000}
      - {name: trailer 3, x: -3.81, cornering_stiffness: 350000, track: 2.04, unsprung_mass: 700, wheel_radius: 0.5,
         roll_stiffness: 700000, roll_damping: 30000, roll_centre_height: 0.6,
         lateral_stiffness: 1800000}
hitches:
  - name: fifth wheel
    kind: fifth_wheel
    x_leading: -2.5     # m, on the tractor relative to its CG
    x_trailing: 5.2     # m, kingpin on the semitrailer relative to its CG
    roll_stiffness: 3000000   # N m/rad, fifth wheel and frames in torsion
    height: 1.2         # m, fifth-wheel plate above the ground
