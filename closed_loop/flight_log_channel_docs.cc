#include "closed_loop/flight_log_channel_docs.h"

namespace slung {

const std::vector<FlightLogChannelDoc>& FlightLogChannelDocs() {
  // clang-format off
  static const std::vector<FlightLogChannelDoc> docs = {
      {"t", "s", "—", "time of the sample (every `simulation.log_period`)"},
      {"x", "m", "inertial", "quadrotor position p_q (plant state)"},
      {"y", "m", "inertial", "quadrotor position p_q"},
      {"z", "m", "inertial", "quadrotor position p_q (z up)"},
      {"vx", "m/s", "inertial", "quadrotor velocity v_q"},
      {"vy", "m/s", "inertial", "quadrotor velocity v_q"},
      {"vz", "m/s", "inertial", "quadrotor velocity v_q"},
      {"alpha", "rad", "cable", "true swing angle α, from the cable direction n = [sin β, −cos β sin α, −cos β cos α] (eq. 2)"},
      {"beta", "rad", "cable", "true swing angle β (eq. 2)"},
      {"alpha_dot", "rad/s", "cable", "rate of α"},
      {"beta_dot", "rad/s", "cable", "rate of β"},
      {"qw", "", "body → inertial", "attitude quaternion, scalar part"},
      {"qx", "", "body → inertial", "attitude quaternion, vector part"},
      {"qy", "", "body → inertial", "attitude quaternion, vector part"},
      {"qz", "", "body → inertial", "attitude quaternion, vector part"},
      {"wx", "rad/s", "body", "body angular velocity Ω"},
      {"wy", "rad/s", "body", "body angular velocity Ω"},
      {"wz", "rad/s", "body", "body angular velocity Ω"},
      {"thrust", "N", "body z", "collective thrust f commanded by the position controller (held between samples with `measurement.hold_controls`), before rotor limits; see `thrust_produced`"},
      {"tau_x", "N·m", "body", "torque τ commanded by the attitude controller (before rotor limits)"},
      {"tau_y", "N·m", "body", "torque τ commanded by the attitude controller"},
      {"tau_z", "N·m", "body", "torque τ commanded by the attitude controller"},
      {"fe_x", "N", "inertial", "external force on the quadrotor alone: its drag relative to the air (eq. 94); the payload's drag is not included (it acts on the payload); 0 without drag"},
      {"fe_y", "N", "inertial", "external force on the quadrotor alone"},
      {"fe_z", "N", "inertial", "external force on the quadrotor alone"},
      {"xl", "m", "inertial", "payload position p_l = p_q + L n"},
      {"yl", "m", "inertial", "payload position p_l"},
      {"zl", "m", "inertial", "payload position p_l"},
      {"tension", "N", "cable", "cable tension (> 0 while taut, 0 while slack; on the ground, the tether's pull)"},
      {"m_hat", "kg", "—", "payload mass estimate m̂ (eq. 69)"},
      {"x_d", "m", "inertial", "reference position p_d of the task (unshaped, also for smc)"},
      {"y_d", "m", "inertial", "reference position p_d"},
      {"z_d", "m", "inertial", "reference position p_d"},
      {"vx_d", "m/s", "inertial", "reference velocity v_d"},
      {"vy_d", "m/s", "inertial", "reference velocity v_d"},
      {"vz_d", "m/s", "inertial", "reference velocity v_d"},
      {"vxl", "m/s", "inertial", "payload velocity v_l = v_q + L ṅ"},
      {"vyl", "m/s", "inertial", "payload velocity v_l"},
      {"vzl", "m/s", "inertial", "payload velocity v_l"},
      {"thrust_produced", "N", "body z", "collective thrust that reaches the plant, after the `rotors:` limits and motor lag; equals `thrust` without `rotors:`"},
      {"rotor_saturated", "", "—", "1 while a rotor is at its limit (the mass estimate is then held), else 0"},
      {"wind_x", "m/s", "inertial", "wind velocity at the vehicle (`wind:`); 0 in calm air"},
      {"wind_y", "m/s", "inertial", "wind velocity"},
      {"wind_z", "m/s", "inertial", "wind velocity"},
      {"alpha_seen", "rad", "cable", "swing angle α as the position controller sees it: the true α, or with `measurement:` the sensor's noisy sample, or the swing Kalman filter's estimate when it is on"},
      {"beta_seen", "rad", "cable", "swing angle β as the position controller sees it"},
      {"alpha_dot_seen", "rad/s", "cable", "rate of α as the position controller sees it"},
      {"beta_dot_seen", "rad/s", "cable", "rate of β as the position controller sees it"},
      {"mode", "", "—", "cable mode: 0 taut, 1 slack, 2 payload on the ground with the cable slack, 3 on the ground with the cable taut (tension below the weight) (docs/model.md, slack cable)"},
      {"d_hat_x", "m/s²", "inertial", "only with `controller.type: disturbance_adaptive`: the external-force estimate δ̂ ≈ F_e/m_q it cancels (docs/disturbance.md §2); held while the rotors saturate or the cable is slack"},
      {"d_hat_y", "m/s²", "inertial", "only with `controller.type: disturbance_adaptive`: δ̂"},
      {"d_hat_z", "m/s²", "inertial", "only with `controller.type: disturbance_adaptive`: δ̂ (0 unless `controller.disturbance.rate` has a vertical rate)"},
  };
  // clang-format on
  return docs;
}

std::string FlightLogChannelsMarkdown() {
  std::string md = "| column | unit | frame | meaning |\n|---|---|---|---|\n";
  for (const FlightLogChannelDoc& d : FlightLogChannelDocs()) {
    md += std::string("| `") + d.name + "` | " + d.unit + " | " + d.frame + " | " + d.meaning +
          " |\n";
  }
  return md;
}

}  // namespace slung
