# The paper's section 3.2 (Fig. 5): the 1D wave of the basic case (validation/scenes/wave_1d.yaml)
# over the contact spring kp. As in validation/sweeps.py, each run ends at 1.4 x (row length) /
# c_chain after the impact (c_chain: the long-wave speed of the chain, validation/wave.py),
# which is why every run has its own end time.
#   ddaframe sweep validation/sweep_files/spring_stiffness.yaml
# (installed: the folder sweep_files of the package ddaframe_validation)

base: ../scenes/wave_1d.yaml

runs:
  - {set: {contact.normal.stiffness: 2.5e+3, time.end: 0.4269}}
  - {set: {contact.normal.stiffness: 5.0e+3, time.end: 0.3166}}
  - {set: {contact.normal.stiffness: 1.0e+4, time.end: 0.2434}}
  - {set: {contact.normal.stiffness: 2.0e+4, time.end: 0.1969}}
  - {set: {contact.normal.stiffness: 4.0e+4, time.end: 0.1689}}

labels:
  contact.normal.stiffness: kp
  time.end: end

collect:
  wave_speed: probes.wave_speed      # m/s, arrival of the peak velocity from disc 2 to disc 10
  peak_strain: probes.peak_strain    # -, most compressive strain of disc 6
  steps: steps

plot:
  x: kp
  y: [wave_speed, peak_strain]
  log_x: true
  title: "1D wave over the contact spring kp (paper section 3.2)"
