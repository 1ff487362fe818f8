#pragma once
// Protobuf schemas as MCAP embeds them: the schema name is the message's full name
// ("tankside.Heading") and the data a serialized google.protobuf.FileDescriptorSet holding
// the message's file and every file it imports, so any reader can decode without our code.

#include <string>

#include <google/protobuf/descriptor.h>

namespace tankside::core::log {

// The FileDescriptorSet for `descriptor`'s file and its imports, dependencies first.
std::string fileDescriptorSetOf(const google::protobuf::Descriptor& descriptor);

}  // namespace tankside::core::log
