# A bad-data segment: NaN Mach, a dropout, a stale (frozen) air-data sensor, an impossible
# mass, contradictory engine signals, air data stamped 30 s in the future and a gross mass
# below the empty mass. The advisor must report each and recover.
name: bad_data
initial: {altitude_ft: 10000, mach: 0.45, heading_deg: 90, gross_mass_kg: 60000, fuel_mass_kg: 10000}
events:
  - {t_s: 15, fail_engine: right}
  - {t_s: 40, inject_fault: {kind: nan_mach, duration_s: 10}}
  - {t_s: 70, inject_fault: {kind: dropout, duration_s: 8}}
  - {t_s: 100, inject_fault: {kind: stale_air_data, duration_s: 10}}
  - {t_s: 130, inject_fault: {kind: inf_mass, duration_s: 8}}
  - {t_s: 160, inject_fault: {kind: engine_contradiction, duration_s: 8}}
  - {t_s: 185, inject_fault: {kind: future_stamp, duration_s: 8}}
  - {t_s: 205, inject_fault: {kind: mass_below_empty, duration_s: 8}}
  - {t_s: 225, end: true}
