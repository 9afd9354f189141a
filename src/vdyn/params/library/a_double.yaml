# A-double: 6x4 tractor, 8.5 m (28 ft) semitrailer, A-dolly, second 8.5 m semitrailer (US "doubles").
# Source: illustrative values of the class chosen by the vdyn developers: single-axle semitrailers of
# 15 t with 7.0 m from the kingpin to the axle, a pintle hook 4.3 m behind the first trailer's CG, a 1.5 t
# dolly with a 2.3 m drawbar and its fifth wheel over the axle; roll data typical of the class (the pintle
# hook transmits no roll). Not a specific product.
name: A-double
description: Tractor, semitrailer, converter dolly, semitrailer
source: illustrative values of the class (vdyn developers)
units:
  - name: tractor
    kind: tractor
    mass: 7000
    yaw_inertia: 25000
    cg_height: 1.0
    roll_inertia: 4000
    steering_ratio: 22
    axles:
      - {name: steer, x: 1.2, cornering_stiffness: 360000, steer: 1.0, track: 2.05, unsprung_mass: 700,
         wheel_radius: 0.52, roll_stiffness: 400000, roll_damping: 20000, roll_centre_height: 0.55}
      - {name: drive 1, x: -2.1, cornering_stiffness: 420000, track: 1.85, tires_per_side: 2, unsprung_mass: 1100,
         wheel_radius: 0.5, roll_stiffness: 800000, roll_damping: 30000, roll_centre_height: 0.75}
      - {name: drive 2, x: -3.4, cornering_stiffness: 420000, track: 1.85, tires_per_side: 2, unsprung_mass: 1100,
         wheel_radius: 0.5, roll_stiffness: 800000, roll_damping: 30000, roll_centre_height: 0.75}
  - name: semitrailer 1
    kind: semitrailer
    mass: 15000
    yaw_inertia: 120000
    cg_height: 1.8
    roll_inertia: 18000
    axles:
      - {name: axle, x: -2.8, cornering_stiffness: 450000, track: 1.85, tires_per_side: 2, unsprung_mass: 800,
         wheel_radius: 0.5, roll_stiffness: 1200000, roll_damping: 40000, roll_centre_height: 0.6}
  - name: dolly
    kind: dolly
    mass: 1500
    yaw_inertia: 1000
    cg_height: 0.8
    roll_inertia: 400
    axles:
      - {name: axle, x: 0.0, cornering_stiffness: 380000, track: 1.85, tires_per_side: 2, unsprung_mass: 800,
         wheel_radius: 0.5, roll_stiffness: 600000, roll_damping: 20000, roll_centre_height: 0.6}
  - name: semitrailer 2
    kind: semitrailer
    mass: 15000
    yaw_inertia: 120000
    cg_height: 1.8
    roll_inertia: 18000
    axles:
      - {name: axle, x: -2.8, cornering_stiffness: 450000, track: 1.85, tires_per_side: 2, unsprung_mass: 800,
         wheel_radius: 0.5, roll_stiffness: 1200000, roll_damping: 40000, roll_centre_height: 0.6}
hitches:
  - {name: fifth wheel, kind: fifth_wheel, x_leading: -2.45, x_trailing: 4.2, roll_stiffness: 3000000, height: 1.2}
  - {name: pintle hook, kind: pin, x_leading: -4.3, x_trailing: 2.3, height: 0.9}   # no roll coupling
  - {name: dolly fifth wheel, kind: fifth_wheel, x_leading: 0.0, x_trailing: 4.2, roll_stiffness: 3000000,
     height: 1.2}
