# Three-axle rigid truck (6x4, 26 t GVW class) with a tandem drive.
# Source: illustrative values of the class chosen by the vdyn developers: 5.8 m from the front axle to the
# tandem centre, 1.3 m tandem spread, 9 t front / 17 t tandem static loads at 26 t, yaw radius of gyration
# 2.8 m; cornering stiffness about 190 kN/rad per steer tire and 100 kN/rad per drive tire (duals), the order
# of magnitude of 315/80R22.5 and 295/80R22.5 tires at these loads; roll stiffness, roll centres and unsprung
# masses typical of steel-sprung axles of the class; lateral stiffness (springs, bushings and tires in series)
# 1.5-2 MN/m per axle. Not a specific product.
name: Rigid truck 6x4
description: Three-axle rigid truck, front steer, tandem drive with dual tires
source: illustrative values of the class (vdyn developers)
units:
  - name: truck
    kind: truck
    mass: 26000
    yaw_inertia: 200000
    cg_height: 1.6
    steering_ratio: 20      # steering-wheel angle per road-wheel angle
    roll_inertia: 30000     # kg m^2, sprung mass about its CG
    axles:
      - name: steer
        x: 3.8
        cornering_stiffness: 380000   # 2 single tires
        steer: 1.0
        track: 2.05
        wheel_radius: 0.52
        unsprung_mass: 700
        roll_stiffness: 600000    # N m/rad, leaf springs and tires in series
        roll_damping: 40000
        roll_centre_height: 0.55
        lateral_stiffness: 1500000   # N/m, leaf springs, bushings and tires in series
      - name: drive 1
        x: -1.35
        cornering_stiffness: 400000   # 4 tires (duals)
        track: 1.85
        tires_per_side: 2
        wheel_radius: 0.5
        unsprung_mass: 1100
        roll_stiffness: 1200000
        roll_damping: 60000
        roll_centre_height: 0.75
        lateral_stiffness: 2000000
      - name: drive 2
        x: -2.65
        cornering_stiffness: 400000
        track: 1.85
        tires_per_side: 2
        wheel_radius: 0.5
        unsprung_mass: 1100
        roll_stiffness: 1200000
        roll_damping: 60000
        roll_centre_height: 0.75
        lateral_stiffness: 2000000
