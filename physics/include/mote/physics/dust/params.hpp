// Parameters of the dust module: the method chosen per scene (none, two-fluid with explicit drag,
// full one fluid with Delta v, terminal-velocity approximation, heavy fluid; two-fluid drag
// explicit or implicit), the drag law and
// the grain properties (PHYSICS.md sections 2-5).
#pragma once
#include "mote/core/types.hpp"

namespace mote {

enum class DustMethod { None, TwoFluid, OneFluid, TerminalVelocity, HeavyFluid };
enum class DragLaw { ConstantK, ConstantTs, Epstein, Stokes, PowerLaw };

struct DustParams {
  DustMethod method = DustMethod::None;
  DragLaw drag = DragLaw::ConstantTs;
  Real K = 1;                 // constant drag coefficient (DragLaw::ConstantK)
  Real ts = Real(0.1);        // constant stopping time (DragLaw::ConstantTs)
  Real grain_size = 1;        // Epstein: grain radius s (code units)
  Real grain_density = 1;     // Epstein, Stokes: intrinsic grain density (code units)
  bool kwok = true;           // Epstein: supersonic correction sqrt(1 + 9 pi dv^2/(128 c_s^2)) (Kwok 1975)
  Real mean_free_path = 1;    // Stokes: gas mean free path lambda (kinematic viscosity lambda v_th / 2)
  Real power = 1;             // PowerLaw: K = K0 |dv|^power (test law with a closed-form dusty box)
  bool sqrt_rho_eps = true;   // TVA: evolve s = sqrt(eps rho) (eps >= 0 by construction), else eps
  Real c_drag = Real(0.9);    // two-fluid explicit drag: dt < c_drag min t_s
  bool implicit_drag = false; // two-fluid: drag as an implicit operator in the kicks (no dt < t_s)
  bool exact_drag_heating = true;  // two-fluid explicit drag with u: heating integrated over the kicks
                                   // (two_fluid.hpp), else its rate at the force evaluation's velocities
  double run_time = 0;        // full one fluid: the planned run length (run.tmax), for the stream-crossing
                              // refusal before the first step; 0: not checked
  long long run_steps = -1;   // and its step limit (run.nmax; -1: none): t_run = min(run_time, run_steps dt)
  Real c_diff = Real(0.2);    // TVA time step: dt < c_diff h^2 / (eps t_s c_s^2); 0.5 (ndspmhd) is unstable
                              // with the kick-drift-kick update on the 1D dusty wave at K = 1

  bool one_fluid() const {
    return method == DustMethod::OneFluid || method == DustMethod::TerminalVelocity || method == DustMethod::HeavyFluid;
  }
  bool full_one_fluid() const { return method == DustMethod::OneFluid; }
  bool evolves_eps() const { return method == DustMethod::OneFluid || method == DustMethod::TerminalVelocity; }
  bool diffuses() const { return method == DustMethod::TerminalVelocity; }
  bool two_fluid() const { return method == DustMethod::TwoFluid; }
  // t_s depends on the relative speed |v_d - v_g| (otherwise it is not needed per pair)
  MOTE_INLINE bool velocity_dependent_drag() const {
    return drag == DragLaw::PowerLaw || drag == DragLaw::Stokes || (drag == DragLaw::Epstein && kwok);
  }
};

inline const char* dust_method_name(DustMethod m) {
  switch (m) {
    case DustMethod::None: return "none";
    case DustMethod::TwoFluid: return "two_fluid";
    case DustMethod::OneFluid: return "one_fluid";
    case DustMethod::TerminalVelocity: return "tva";
    case DustMethod::HeavyFluid: return "heavy";
  }
  return "?";
}

}  // namespace mote
