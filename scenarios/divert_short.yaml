# A short diversion for CI (test/test_diversion_leg.py): off the New South Wales coast at the
# one-engine best-range speed, the right engine shut down, the advice flown, then a divert to
# the advisor's best alternate (a turn onto its course) and a steady leg toward it, long enough
# for the summary to hold the plan to the fuel the sim burns.
name: divert_short
initial: {altitude_ft: 10000, mach: 0.468, heading_deg: 225, gross_mass_kg: 60000,
          fuel_mass_kg: 9000, latitude_deg: -33.9461, longitude_deg: 152.2601}
events:
  - {t_s: 5, fail_engine: right}
  - {t_s: 6, set_objective: range}
  - {t_s: 7, follow_advisor: true}
  - {t_s: 20, divert: {bank_deg: 20}}
  - {t_s: 240, end: true}
