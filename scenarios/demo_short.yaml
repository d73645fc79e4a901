# A short version of the demo for CI (test/test_demo.py): shutdown, endurance speed, a left and
# a right 90° turn, the objective switched to range (the acceleration must not move the perf
# factor; the range leg is too short to settle, and the summary must say so), the end.
name: demo_short
initial: {altitude_ft: 10000, mach: 0.39, heading_deg: 90, gross_mass_kg: 60000, fuel_mass_kg: 10000}
events:
  - {t_s: 20, fail_engine: right}
  - {t_s: 22, follow_advisor: true}
  - {t_s: 130, turn: {heading_change_deg: -90, bank_deg: 20}}
  - {t_s: 210, turn: {heading_change_deg: 90, bank_deg: 20}}
  - {t_s: 285, set_objective: range}
  - {t_s: 345, end: true}
