# A short version of the demo for CI (test/test_demo.py): shutdown, endurance speed, the
# objective switched to range (the acceleration must not move the perf factor), the end.
name: demo_short
initial: {altitude_ft: 10000, mach: 0.42, heading_deg: 90, gross_mass_kg: 60000, fuel_mass_kg: 10000}
events:
  - {t_s: 20, fail_engine: right}
  - {t_s: 22, follow_advisor: true}
  - {t_s: 140, set_objective: range}
  - {t_s: 200, end: true}
