# Three-axle rigid truck (6x4, 26 t GVW class) with a tandem drive.
# Source: illustrative values of the class chosen by the vdyn developers: 5.8 m from the front axle to the
# tandem centre, 1.3 m tandem spread, 9 t front / 17 t tandem static loads at 26 t, yaw radius of gyration
# 2.8 m; cornering stiffness about 190 kN/rad per steer tire and 100 kN/rad per drive tire (duals), the order
# of magnitude of 315/80R22.5 and 295/80R22.5 tires at these loads; roll stiffness, roll centres and unsprung
# masses typical of steel-sprung axles of the class, given in supplier terms (spring rates and spacing,
# anti-roll stiffness, tire vertical and lateral stiffness). Not a specific product.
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
        roll_damping: 40000
        roll_centre_height: 0.55
        suspension:               # in supplier terms; roll and lateral stiffness follow (vdyn check)
          spring_rate: 300000             # N/m, one leaf spring
          spring_spacing: 0.9             # m
          auxiliary_roll_stiffness: 700000  # N m/rad, anti-roll bar
          tire_vertical_stiffness: 900000   # N/m per tire
          lateral_stiffness: 4000000        # N/m, springs and bushings
          tire_lateral_stiffness: 800000    # N/m per tire
      - name: drive 1
        x: -1.35
        cornering_stiffness: 400000   # 4 tires (duals)
        track: 1.85
        tires_per_side: 2
        wheel_radius: 0.5
        unsprung_mass: 1100
        roll_damping: 60000
        roll_centre_height: 0.75
        suspension:
          spring_rate: 600000
          spring_spacing: 1.0
          auxiliary_roll_stiffness: 1800000
          tire_vertical_stiffness: 800000
          dual_spacing: 0.35
          lateral_stiffness: 4000000
          tire_lateral_stiffness: 800000
      - name: drive 2
        x: -2.65
        cornering_stiffness: 400000
        track: 1.85
        tires_per_side: 2
        wheel_radius: 0.5
        unsprung_mass: 1100
        roll_damping: 60000
        roll_centre_height: 0.75
        suspension:
          spring_rate: 600000
          spring_spacing: 1.0
          auxiliary_roll_stiffness: 1800000
          tire_vertical_stiffness: 800000
          dual_spacing: 0.35
          lateral_stiffness: 4000000
          tire_lateral_stiffness: 800000
