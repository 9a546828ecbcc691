// A researcher's own program linking the installed passivearm::core.
#include <cstdio>
#include <passivearm/model/dynamics.hpp>
#include <passivearm/model/model.hpp>

int main() {
  const passivearm::Model model = passivearm::Model::FromDescription(passivearm::PaperArm());
  passivearm::Vector q(2);
  q << 0.0, 0.0;
  passivearm::Matrix M;
  passivearm::InertiaMatrix(model, q, M);
  // M22 = m2 L² / 3 = 0.03 for the paper's arm.
  const bool ok = M(1, 1) > 0.0299999 && M(1, 1) < 0.0300001;
  std::printf("M22 = %.6f %s\n", M(1, 1), ok ? "ok" : "WRONG");
  return ok ? 0 : 1;
}
