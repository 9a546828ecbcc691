# How the double_pendulum design C.0 recordings become a passivearm/1 log (docs/import.md).
# Both joints are driven (some recordings leave one motor unpowered: its commanded torque is 0).
time: {column: time, unit: s}
joints:
  - name: shoulder
    type: active
    position: {column: pos_meas1, unit: rad}
    velocity: {column: vel_meas1, unit: rad/s}
    torque: {column: tau_con1, unit: N m}
    measured_torque: {column: tau_meas1, unit: N m}
  - name: elbow
    type: active
    position: {column: pos_meas2, unit: rad}
    velocity: {column: vel_meas2, unit: rad/s}
    torque: {column: tau_con2, unit: N m}
    measured_torque: {column: tau_meas2, unit: N m}
