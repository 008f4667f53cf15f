// ConstraintVelocity's field table (include/holotrack/task/constraint_fields.hpp).
#include "holotrack/task/constraint_fields.hpp"

namespace holotrack::task {

const io::FieldTable<ConstraintVelocity>& constraint_velocity_fields() {
  using S = ConstraintVelocity;
  static const io::FieldTable<S> table{
      io::custom_field<S>("offset", "m/s or rad/s, m values", "zeros", "the constant part, one value per row of D"),
      io::custom_field<S>("amplitude", "m/s or rad/s, m values", "zeros", "the sinusoid's amplitude, per row"),
      io::number_field("omega_radps", &S::omega_radps, io::any_finite("a finite angular frequency"), "rad/s",
                       "omega, the sinusoid's angular frequency (0: constant)"),
      io::number_field("phase", &S::phase_rad, io::any_finite("a finite phase"), "rad", "phase", io::angle_units()),
  };
  return table;
}

}  // namespace holotrack::task
