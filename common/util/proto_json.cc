#include "util/proto_json.h"

#include <google/protobuf/descriptor.h>
#include <google/protobuf/reflection.h>

namespace gp {
namespace {

namespace pb = google::protobuf;
using FD = pb::FieldDescriptor;

void write_value(const pb::Message& m, const FD* f, int index, JsonWriter& out) {
  const pb::Reflection* r = m.GetReflection();
  const bool rep = index >= 0;
  switch (f->cpp_type()) {
    case FD::CPPTYPE_INT32:
      out.value(static_cast<long long>(rep ? r->GetRepeatedInt32(m, f, index) : r->GetInt32(m, f)));
      break;
    case FD::CPPTYPE_INT64:
      out.value(static_cast<long long>(rep ? r->GetRepeatedInt64(m, f, index) : r->GetInt64(m, f)));
      break;
    case FD::CPPTYPE_UINT32:
      out.value(rep ? r->GetRepeatedUInt32(m, f, index) : r->GetUInt32(m, f));
      break;
    case FD::CPPTYPE_UINT64:
      out.value(static_cast<unsigned long long>(rep ? r->GetRepeatedUInt64(m, f, index)
                                                    : r->GetUInt64(m, f)));
      break;
    case FD::CPPTYPE_DOUBLE:
      out.value(rep ? r->GetRepeatedDouble(m, f, index) : r->GetDouble(m, f));
      break;
    case FD::CPPTYPE_FLOAT:
      out.value(static_cast<double>(rep ? r->GetRepeatedFloat(m, f, index) : r->GetFloat(m, f)));
      break;
    case FD::CPPTYPE_BOOL:
      out.value(rep ? r->GetRepeatedBool(m, f, index) : r->GetBool(m, f));
      break;
    case FD::CPPTYPE_ENUM:
      out.value((rep ? r->GetRepeatedEnum(m, f, index) : r->GetEnum(m, f))->name());
      break;
    case FD::CPPTYPE_STRING: {
      const std::string s = rep ? r->GetRepeatedString(m, f, index) : r->GetString(m, f);
      if (f->type() == FD::TYPE_BYTES) {
        out.value(static_cast<unsigned long long>(s.size()));
      } else {
        out.value(s);
      }
      break;
    }
    case FD::CPPTYPE_MESSAGE:
      write_proto_json(rep ? r->GetRepeatedMessage(m, f, index) : r->GetMessage(m, f), out);
      break;
  }
}

// A map field is a repeated message of {key, value}; keys become strings.
void write_map(const pb::Message& m, const FD* f, JsonWriter& out) {
  const pb::Reflection* r = m.GetReflection();
  out.begin_object();
  for (int i = 0, n = r->FieldSize(m, f); i < n; ++i) {
    const pb::Message& entry = r->GetRepeatedMessage(m, f, i);
    const FD* key = entry.GetDescriptor()->map_key();
    const pb::Reflection* er = entry.GetReflection();
    std::string k;
    switch (key->cpp_type()) {
      case FD::CPPTYPE_STRING:
        k = er->GetString(entry, key);
        break;
      case FD::CPPTYPE_INT32:
        k = std::to_string(er->GetInt32(entry, key));
        break;
      case FD::CPPTYPE_INT64:
        k = std::to_string(er->GetInt64(entry, key));
        break;
      case FD::CPPTYPE_UINT32:
        k = std::to_string(er->GetUInt32(entry, key));
        break;
      case FD::CPPTYPE_UINT64:
        k = std::to_string(er->GetUInt64(entry, key));
        break;
      case FD::CPPTYPE_BOOL:
        k = er->GetBool(entry, key) ? "true" : "false";
        break;
      default:
        break;
    }
    out.key(k);
    write_value(entry, entry.GetDescriptor()->map_value(), -1, out);
  }
  out.end_object();
}

}  // namespace

void write_proto_json(const pb::Message& m, JsonWriter& out) {
  const pb::Descriptor* d = m.GetDescriptor();
  const pb::Reflection* r = m.GetReflection();
  out.begin_object();
  for (int i = 0; i < d->field_count(); ++i) {
    const FD* f = d->field(i);
    if (f->is_map()) {
      out.key(f->name());
      write_map(m, f, out);
    } else if (f->is_repeated()) {
      out.key(f->name()).begin_array();
      for (int j = 0, n = r->FieldSize(m, f); j < n; ++j) write_value(m, f, j, out);
      out.end_array();
    } else if (!f->has_presence() || r->HasField(m, f)) {
      // Sub-messages, oneof members and `optional` scalars only when set.
      out.key(f->name());
      write_value(m, f, -1, out);
    }
  }
  out.end_object();
}

std::string proto_to_json_line(const pb::Message& message) {
  JsonWriter out(0);
  write_proto_json(message, out);
  return out.str();
}

}  // namespace gp
