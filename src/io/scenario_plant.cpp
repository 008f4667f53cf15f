// The scenario's plant section: PlantSpec's field table, its validate(), and read_plant.
#include <climits>
#include <filesystem>

#include "scenario_fields.hpp"
#include "scenario_sections.hpp"

namespace holotrack::io {

const FieldTable<PlantSpec>& PlantSpec::fields() {
  using S = PlantSpec;
  static const FieldTable<S> table = [] {
    FieldTable<S> t{
        word_field<S, PlantKind>(
            "type", &S::kind,
            {{"ideal", PlantKind::Ideal}, {"kinematic", PlantKind::Kinematic}, {"mujoco", PlantKind::Mujoco}},
            "`ideal`: theta(k+1) = theta(k) + T u exactly; `kinematic`: the realistic arm "
            "below (thesis 2.3); `mujoco`: the arm's rigid-body dynamics in MuJoCo with a "
            "velocity servo per joint (`sim::MujocoPlant`)"),
        number_field("bandwidth_hz", &S::bandwidth_hz, positive("a bandwidth > 0 Hz"), "Hz",
                     "`kinematic`: internal joint-velocity loop as a first-order lag, theta'' = 2 pi f (u - theta'); "
                     "`mujoco`: sets the servo gains when `kv` is absent, K_v,i = max(0, 2 pi f M_ii(theta_0) - D_i)"),
        integer_field("substeps", &S::substeps, 1, 100000, "an integer in [1, 100000]",
                      "integration sub-steps per period (joint limits are checked after each)"),
        number_field("latency_s", &S::latency_s, non_negative("a latency >= 0"), "s",
                     "command delay (any value; fractions of a period are split exactly)"),
        number_field("encoder_resolution", &S::encoder_resolution_rad, non_negative("a resolution >= 0"), "rad",
                     "quantisation of the measured angles (0 = none)", angle_units()),
        number_field("angle_noise", &S::angle_noise_rad, non_negative("a noise level >= 0"), "rad",
                     "standard deviation of white noise on the measured angles", angle_units()),
        number_field("position_disturbance", &S::position_disturbance_m, non_negative("a disturbance amplitude >= 0"),
                     "m", "amplitude of a slow offset of the real tip from the model's (Baxter: 5 mm, thesis 4.2)",
                     length_units()),
        number_field("link_error", &S::link_error_m, non_negative("a standard deviation >= 0"), "m",
                     "the arm's link-length errors: each joint origin's translation (URDF `<origin xyz>`, fixed joints "
                     "before it folded in) is off by N(0, s^2) per axis, drawn from `seed`; the controllers keep the "
                     "model (0 = the model is the arm)",
                     length_units()),
        number_field("joint_offset", &S::joint_offset_rad, non_negative("a standard deviation >= 0"), "rad",
                     "the arm's zero-offset errors: each revolute joint is at q + N(0, s^2) when its encoder reads q, "
                     "drawn from `seed`",
                     angle_units()),
        integer_field("seed", &S::seed, 0, UINT_MAX, "an integer in [0, 4294967295]",
                      "seed of the noise, the disturbance and the arm's errors"),
        custom_field<S>("mjcf", "path", "the model's `urdf` with extension `.xml`",
                        "`mujoco`: the MuJoCo model, relative to the scenario's folder; it must have exactly the "
                        "robot's joints (matched by name) and a `<velocity>` actuator on each (models/baxter/*.xml)"),
        number_field("timestep_s", &S::timestep_s, positive("a time step > 0 s"), "s",
                     "`mujoco`: largest MuJoCo step; the step is T / ceil(T / timestep_s), so it divides the period"),
        gains_field<S>("kv", &S::kv, true, non_negative("gains >= 0 N m s/rad"), "N m s/rad",
                       "`mujoco`: servo gains, one per joint or one number for all"),
        flag_field<S>("gravity_compensation", &S::gravity_compensation,
                      "`mujoco`: the drive adds MuJoCo's bias torques (gravity, Coriolis), as Baxter's controller "
                      "compensates gravity"),
    };
    t[12].default_text = "from `bandwidth_hz`";
    return t;
  }();
  return table;
}

void PlantSpec::validate(int dof, const std::string& source, const std::string& key) const {
  validate_fields(fields(), *this, {3, dof}, source, key);
}

namespace detail {

PlantSpec read_plant(const YamlNode& plant, const std::string& folder, const std::string& urdf_path, int dof) {
  PlantSpec out;
  out.mjcf_path = std::filesystem::path(urdf_path).replace_extension(".xml").string();
  if (plant.is_null()) return out;
  plant.check_keys(keys_of(PlantSpec::fields()));
  const FieldContext context{3, dof};
  read_fields(plant, PlantSpec::fields(), context, out);
  if (const auto m = plant.find("mjcf")) {
    std::filesystem::path path = m->as_string();
    if (path.is_relative()) path = std::filesystem::path(folder) / path;
    out.mjcf_path = path.lexically_normal().string();
    std::error_code ec;
    if (!std::filesystem::is_regular_file(out.mjcf_path, ec))
      m->fail("no MuJoCo model (MJCF) file at '" + out.mjcf_path + "'");
  }
  validate_fields_at(plant, PlantSpec::fields(), out, context);
  return out;
}

}  // namespace detail
}  // namespace holotrack::io
