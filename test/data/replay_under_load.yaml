# A minute of flight for test_replay_under_load.py: an engine failure at 10 s, the advised
# speed followed from 12 s; recorded beside a CPU burner on every core.
name: replay_under_load
initial: {altitude_ft: 10000, mach: 0.42, heading_deg: 90, gross_mass_kg: 60000, fuel_mass_kg: 10000}
events:
  - {t_s: 10, fail_engine: right}
  - {t_s: 12, follow_advisor: true}
  - {t_s: 60, end: true}
