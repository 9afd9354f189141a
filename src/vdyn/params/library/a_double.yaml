# A-double: 6x4 tractor, 8.5 m (28 ft) semitrailer, A-dolly, second 8.5 m semitrailer (US "doubles").
# Source: illustrative values of the class chosen by the vdyn developers: single-axle semitrailers of
# 15 t with 7.0 m from the kingpin to the axle, a pintle hook 4.3 m behind the first trailer's CG, a 1.5 t
# dolly with a 2.3 m drawbar and its fifth wheel over the axle. Not a specific product.
name: A-double
description: Tractor, semitrailer, converter dolly, semitrailer
source: illustrative values of the class (vdyn developers)
units:
  - name: tractor
    kind: tractor
    mass: 7000
    yaw_inertia: 25000
    cg_height: 1.0
    axles:
      - {name: steer, x: 1.2, cornering_stiffness: 360000, steer: 1.0}
      - {name: drive 1, x: -2.1, cornering_stiffness: 420000}
      - {name: drive 2, x: -3.4, cornering_stiffness: 420000}
  - name: semitrailer 1
    kind: semitrailer
    mass: 15000
    yaw_inertia: 120000
    cg_height: 1.8
    axles:
      - {name: axle, x: -2.8, cornering_stiffness: 450000}
  - name: dolly
    kind: dolly
    mass: 1500
    yaw_inertia: 1000
    axles:
      - {name: axle, x: 0.0, cornering_stiffness: 380000}
  - name: semitrailer 2
    kind: semitrailer
    mass: 15000
    yaw_inertia: 120000
    cg_height: 1.8
    axles:
      - {name: axle, x: -2.8, cornering_stiffness: 450000}
hitches:
  - {name: fifth wheel, kind: fifth_wheel, x_leading: -2.45, x_trailing: 4.2}
  - {name: pintle hook, kind: pin, x_leading: -4.3, x_trailing: 2.3}
  - {name: dolly fifth wheel, kind: fifth_wheel, x_leading: 0.0, x_trailing: 4.2}
