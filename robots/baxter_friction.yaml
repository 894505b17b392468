# The "true" joint friction of the simulated Baxter (6.11), for sensorless runs.
# Its magnitudes follow Table 7.1 of the thesis (identified on the ABB FRIDA, joint i of
# each arm -> Baxter's joint i: s0 s1 e0 e1 w0 w1 w2); they are not Baxter's own values.
# d_p, d_n [N·m·s/rad], tc_p, tc_n [N·m]; linear between -band and +band [rad/s].
band: 0.01
joints:
  left_s0: {d_p: 0.8836, tc_p: 1.1831, d_n: 1.4956, tc_n: 2.1853}
  left_s1: {d_p: 1.0068, tc_p: 0.2711, d_n: 1.5461, tc_n: 1.9341}
  left_e0: {d_p: 0.5, tc_p: 1.1824, d_n: 0.6275, tc_n: 0.2882}
  left_e1: {d_p: 0.6551, tc_p: 0.3625, d_n: 0.4895, tc_n: 0.9251}
  left_w0: {d_p: 0.0765, tc_p: 0.2828, d_n: 0.0662, tc_n: 0.3848}
  left_w1: {d_p: 0.0528, tc_p: 0.2544, d_n: 0.0656, tc_n: 0.2443}
  left_w2: {d_p: 0.0609, tc_p: 0.2756, d_n: 0.0491, tc_n: 0.3649}
  right_s0: {d_p: 0.8836, tc_p: 1.1831, d_n: 1.4956, tc_n: 2.1853}
  right_s1: {d_p: 1.0068, tc_p: 0.2711, d_n: 1.5461, tc_n: 1.9341}
  right_e0: {d_p: 0.5, tc_p: 1.1824, d_n: 0.6275, tc_n: 0.2882}
  right_e1: {d_p: 0.6551, tc_p: 0.3625, d_n: 0.4895, tc_n: 0.9251}
  right_w0: {d_p: 0.0765, tc_p: 0.2828, d_n: 0.0662, tc_n: 0.3848}
  right_w1: {d_p: 0.0528, tc_p: 0.2544, d_n: 0.0656, tc_n: 0.2443}
  right_w2: {d_p: 0.0609, tc_p: 0.2756, d_n: 0.0491, tc_n: 0.3649}
