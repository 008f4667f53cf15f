// The keys of task.remote_centre (include/holotrack/task/remote_centre_fields.hpp).
#include "holotrack/task/remote_centre_fields.hpp"

namespace holotrack::task {
namespace {

// A point of three lengths, spelled base_m | base_mm.
io::Field<RemoteCentre> point_field(std::string base, std::string unit, std::string meaning) {
  return io::spelled(io::custom_field<RemoteCentre>(std::move(base), std::move(unit), "", std::move(meaning)),
                     io::length_units());
}

}  // namespace

const io::FieldTable<RemoteCentre>& remote_centre_fields() {
  using S = RemoteCentre;
  static const io::FieldTable<S> table{
      io::custom_field<S>("name", "string", "`rcm`", "label"),
      io::custom_field<S>("link", "link name", "", "the link both shaft points are on (one of `link`, `frame`)"),
      io::custom_field<S>("frame", "integer 3..n", "", "or: the joint frame F_frame both are on"),
      point_field("shaft_start", "m / mm, 3 values", "p_1 in that link's coordinates"),
      point_field("shaft_end", "m / mm, 3 values", "p_2 (at least 1 mm from p_1)"),
      point_field("trocar", "m / mm, 3 values", "the trocar in the base frame; or:"),
      point_field("trocar_along_shaft", "m / mm, in [0, shaft length]",
                  "the trocar where the shaft is that far from p_1 at the start configuration"),
  };
  return table;
}

}  // namespace holotrack::task
