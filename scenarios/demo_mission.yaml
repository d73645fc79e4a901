# The README's demo: AEO cruise at 10,000 ft, the right engine shut down on purpose to loiter,
# the advised endurance speed and bank flown, a left and a right turn, the objective switched
# to range, a divert. Timed so that each leg settles before it is compared: the slow-down to
# the endurance speed (the autothrottle slews at 0.2 m/s²) is over by about 250 s, and on one
# engine the acceleration to the best-range speed takes some 500 s (a few kN to spare). Then
# a divert: the turn onto the course to the advisor's best alternate and a leg toward it, on
# which the summary holds the plan to the fuel the sim burns.
name: demo_mission
# off the New South Wales coast, 100 km east of Sydney (the thesis is from UNSW), heading east
initial: {altitude_ft: 10000, mach: 0.45, heading_deg: 90, gross_mass_kg: 60000, fuel_mass_kg: 10000,
          latitude_deg: -33.9461, longitude_deg: 152.2601}
events:
  - {t_s: 60, fail_engine: right}
  - {t_s: 62, set_objective: endurance}
  - {t_s: 65, follow_advisor: true}
  - {t_s: 420, turn: {heading_change_deg: -180, bank_deg: 20}}
  - {t_s: 600, turn: {heading_change_deg: 180, bank_deg: 20}}
  - {t_s: 780, set_objective: range}
  - {t_s: 1600, divert: {bank_deg: 20}}
  - {t_s: 2100, end: true}
