# How the lab logger's columns become a passivearm/1 log (docs/import.md).
# The logger writes milliseconds, degrees, the motor current of joint 1 (torque constant
# 0.12 N m/A behind a 1:100 harmonic drive, so tau = 0.12 * 100 * i) and the brake state of
# joint 2, whose encoder is mounted the other way round (sign -1).
delimiter: ","
comment: "#"
time: {column: t_ms, unit: ms}
joints:
  - name: shoulder
    type: active
    position: {column: shoulder_deg, unit: deg}
    torque: {column: shoulder_current_A, unit: A, torque_constant: 0.12, gear_ratio: 100}
  - name: elbow
    type: passive
    position: {column: elbow_deg, unit: deg, sign: -1}
    brake: {column: elbow_brake, engaged: 1}
