name: straight track, vertical sine irregularity A = 0.5 mm, lambda = 97.2 m (verification)
source: the paper's verification case 2 (Zhang et al.)
rail_profile: ../profiles/MBench_UIC60_v3.prr
track_gauge: 1435 mm
friction: 0.3
young_modulus: 210 GPa
poisson_ratio: 0.28
rail_crown_radius: 300 mm
contact_damping: 1e5 N*s/m
fade_in_length: 50 m
irregularity: {kind: sine, channel: vertical, amplitude: 0.5 mm, wavelength: 97.2 m}
