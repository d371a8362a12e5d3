// Parameters of the SPH hydrodynamics module: kernel, smoothing length, equation of state,
// dissipation (artificial viscosity and conductivity, viscosity switch) and time-step factors.
#pragma once
#include <string>

#include "mote/core/types.hpp"
#include "mote/physics/kernels.hpp"

namespace mote {

enum class Eos { Adiabatic, Isothermal, LocallyIsothermal };
enum class ViscositySwitch { None, MorrisMonaghan, CullenDehnen };

struct HydroParams {
  int dim = 3;
  KernelType kernel = KernelType::M4;
  Real hfact = Real(1.2);
  Real tol_h = Real(1e-6);      // |dh|/h at which the Newton-Raphson iteration stops
  int max_h_iterations = 60;

  Eos eos = Eos::Adiabatic;
  Real gamma = Real(5) / 3;
  Real cs0 = 1;                 // isothermal sound speed (at r0 for the locally isothermal EOS)
  Real q_cs = Real(0.25);       // locally isothermal: c_s = cs0 (R/r0)^-q (cylindrical R)
  Real r0 = 1;

  Real alpha = 1;               // viscosity parameter (initial value with a switch)
  Real alpha_min = Real(0.1);
  Real alpha_max = 1;
  Real beta = 2;                // signal-velocity beta
  Real alpha_u = 1;             // artificial conductivity
  ViscositySwitch visc_switch = ViscositySwitch::None;
  Real sigma_decay = Real(0.1);

  Real c_cour = Real(0.3);
  Real c_force = Real(0.25);
  Real skin = Real(0.1);        // neighbour-list skin, as a fraction of the search radius
  bool cache_neighbours = true;

  bool evolve_u() const { return eos == Eos::Adiabatic; }
  bool viscosity() const { return alpha > 0 || visc_switch != ViscositySwitch::None; }
};

inline const char* eos_name(Eos e) {
  switch (e) {
    case Eos::Adiabatic: return "adiabatic";
    case Eos::Isothermal: return "isothermal";
    case Eos::LocallyIsothermal: return "locally_isothermal";
  }
  return "?";
}

}  // namespace mote
