// The model section: the network to train and its features, read by
// modelspec/model_proto.h; its whole numbers are checked here first, so a bad
// one gets its range and line.
#include "config/sections.h"

#include <google/protobuf/message.h>

#include <string>
#include <vector>

#include "config/count_ranges.h"
#include "config/field_checks.h"
#include "modelspec/model_proto.h"

namespace gp {
namespace {

using google::protobuf::FieldDescriptor;

// Every whole number under `m` that has a range, checked against it (the
// model's reader says only "must be >= 1").
void check_counts(const google::protobuf::Message& m, const std::string& prefix,
                  const FieldLocator& loc) {
  const google::protobuf::Reflection* r = m.GetReflection();
  std::vector<const FieldDescriptor*> fields;
  r->ListFields(m, &fields);
  for (const FieldDescriptor* f : fields) {
    const std::string path = prefix + f->name();
    if (f->is_repeated() || !count_range(path)) {
      if (f->cpp_type() == FieldDescriptor::CPPTYPE_MESSAGE && !f->is_repeated())
        check_counts(r->GetMessage(m, f), path + ".", loc);
    } else if (f->cpp_type() == FieldDescriptor::CPPTYPE_UINT32) {
      checked_uint(loc, path, r->GetUInt32(m, f));
    } else if (f->cpp_type() == FieldDescriptor::CPPTYPE_UINT64) {
      checked_uint(loc, path, r->GetUInt64(m, f));
    }
  }
}

}  // namespace

void load_model_section(RunSetup& s, const FieldLocator& loc) {
  check_counts(s.config.model(), "model.", loc);
  try {
    s.model = model_spec_from_proto(s.config.model(), MissingFields::kUseDefaults);
  } catch (const ModelSpecError& e) {
    loc.fail("model." + e.field(), e.reason());
  }
  // Held robots are known only where the features hold them back.
  if (s.config.imitation().has_held_label_factor() && !s.model.features.hold_unsafe_goals) {
    loc.fail("imitation.held_label_factor",
             "needs model.features.hold_unsafe_goals (no robot is held back without it), got " +
                 config_number(s.imitation.held_label_factor));
  }
}

}  // namespace gp
