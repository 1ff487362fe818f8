#pragma once
// Serialises MCAP records into a byte buffer (see mcap_records.h for the layout rules). Each
// append function returns the number of bytes it added: the whole record, opcode and length
// prefix included, which is what chunk and summary indexes store.

#include <cstddef>
#include <cstdint>
#include <vector>

#include "tankside/core/log/mcap_records.h"

namespace tankside::core::log {

using Bytes = std::vector<std::uint8_t>;

void appendMagic(Bytes& out);
std::uint64_t appendHeader(Bytes& out, const McapHeader& header);
std::uint64_t appendFooter(Bytes& out, const McapFooter& footer);
std::uint64_t appendSchema(Bytes& out, const McapSchema& schema);
std::uint64_t appendChannel(Bytes& out, const McapChannel& channel);
std::uint64_t appendMessage(Bytes& out, const McapMessageHeader& header, const void* data,
                            std::size_t size);
// `records` are the chunk's records after compression; header.records_* are ignored.
std::uint64_t appendChunk(Bytes& out, const McapChunkHeader& header, const void* records,
                          std::size_t records_size);
std::uint64_t appendMessageIndex(Bytes& out, const McapMessageIndex& index);
std::uint64_t appendChunkIndex(Bytes& out, const McapChunkIndex& index);
std::uint64_t appendStatistics(Bytes& out, const McapStatistics& statistics);
std::uint64_t appendMetadata(Bytes& out, const McapMetadata& metadata);
std::uint64_t appendMetadataIndex(Bytes& out, const McapMetadataIndex& index);
std::uint64_t appendSummaryOffset(Bytes& out, const McapSummaryOffset& offset);
std::uint64_t appendDataEnd(Bytes& out, std::uint32_t data_section_crc);

}  // namespace tankside::core::log
