# 6x4 tractor with the same 3-axle semitrailer empty (tare), for loaded/empty comparisons.
# Source: as tractor_semitrailer.yaml (illustrative values of the class, vdyn developers); the empty trailer
# of 7 t has its CG 1.4 m high and 0.2 m further forward, and a yaw inertia of 150 000 kg m^2.
name: Tractor-semitrailer 6x4 + 3-axle, empty
description: Five-axle tractor-semitrailer, empty trailer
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
    mass: 7000
    yaw_inertia: 150000
    cg_height: 1.4
    roll_inertia: 9000      # kg m^2, empty semitrailer about its CG
    axles:
      - {name: trailer 1, x: -1.39, cornering_stiffness: 350000, track: 2.04, unsprung_mass: 700, wheel_radius: 0.5,
         roll_stiffness: 700000, roll_damping: 30000, roll_centre_height: 0.6,
         lateral_stiffness: 1800000}
      - {name: trailer 2, x: -2.7, cornering_stiffness: 350000, track: 2.04, unsprung_mass: 700, wheel_radius: 0.5,
         roll_stiffness: 700000, roll_damping: 30000, roll_centre_height: 0.6,
         lateral_stiffness: 1800000}
      - {name: trailer 3, x: -4.01, cornering_stiffness: 350000, track: 2.04, unsprung_mass: 700, wheel_radius: 0.5,
         roll_stiffness: 700000, roll_damping: 30000, roll_centre_height: 0.6,
         lateral_stiffness: 1800000}
hitches:
  - name: fifth wheel
    kind: fifth_wheel
    x_leading: -2.5     # m, on the tractor relative to its CG
    x_trailing: 5.0     # m, kingpin on the semitrailer relative to its CG
    roll_stiffness: 3000000   # N m/rad, fifth wheel and frames in torsion
    height: 1.2         # m, fifth-wheel plate above the ground
