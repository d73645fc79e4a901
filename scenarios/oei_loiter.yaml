# Deliberate shutdown for loiter at 10,000 ft: endurance speed, left and right turns, then the
# objective switched to range.
name: oei_loiter
initial: {altitude_ft: 10000, mach: 0.45, heading_deg: 90, gross_mass_kg: 60000, fuel_mass_kg: 10000}
events:
  - {t_s: 30, fail_engine: right}
  - {t_s: 40, set_objective: endurance}
  - {t_s: 45, follow_advisor: true}
  - {t_s: 200, turn: {heading_change_deg: -180, bank_deg: 20}}
  - {t_s: 360, turn: {heading_change_deg: 180, bank_deg: 20}}
  - {t_s: 520, set_objective: range}
  - {t_s: 700, end: true}
