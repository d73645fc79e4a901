# An engine failure in cruise at 10,000 ft, then the advised endurance speed is flown.
name: cruise_failure_10kft
initial: {altitude_ft: 10000, mach: 0.45, heading_deg: 90, gross_mass_kg: 60000, fuel_mass_kg: 10000}
events:
  - {t_s: 20, fail_engine: right}
  - {t_s: 40, follow_advisor: true}
  - {t_s: 300, end: true}
