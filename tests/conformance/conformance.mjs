// Independent check that Tankside's mission logs are real MCAP: read them with @mcap/core,
// decode every message through the protobuf schemas embedded in the file (protobufjs), check
// counts, times, CRCs and field values against expected.json; then write a log with @mcap/core
// for Tankside's reader to check.
//
//   node conformance.mjs check DIR    (DIR holds expected.json and the logs it names)
//   node conformance.mjs write FILE [--unchunked]
import { readFile, writeFile } from "node:fs/promises";
import process from "node:process";

import { McapIndexedReader, McapStreamReader, McapWriter } from "@mcap/core";
import { decompress as zstdDecompress } from "fzstd";
import lz4 from "lz4js";
import protobuf from "protobufjs";
import descriptor from "protobufjs/ext/descriptor/index.js";

const decompressHandlers = {
  zstd: (buffer, size) => checkedSize(zstdDecompress(buffer), size, "zstd"),
  lz4: (buffer, size) => checkedSize(Uint8Array.from(lz4.decompress(buffer)), size, "lz4"),
};

function checkedSize(bytes, size, codec) {
  if (BigInt(bytes.byteLength) !== size) {
    throw new Error(`${codec} chunk decompressed to ${bytes.byteLength} bytes, expected ${size}`);
  }
  return bytes;
}

// CRC-32 (IEEE, reflected), written here so that the check does not trust either library.
const crcTable = (() => {
  const table = new Uint32Array(256);
  for (let n = 0; n < 256; n++) {
    let c = n;
    for (let k = 0; k < 8; k++) c = c & 1 ? 0xedb88320 ^ (c >>> 1) : c >>> 1;
    table[n] = c >>> 0;
  }
  return table;
})();
function crc32(bytes) {
  let c = 0xffffffff;
  for (let i = 0; i < bytes.length; i++) c = crcTable[(c ^ bytes[i]) & 0xff] ^ (c >>> 8);
  return (c ^ 0xffffffff) >>> 0;
}

let failures = 0;
function expect(condition, message) {
  if (!condition) {
    failures++;
    console.error(`FAIL: ${message}`);
  }
}

function readableOf(bytes) {
  return {
    size: async () => BigInt(bytes.byteLength),
    read: async (offset, size) => bytes.subarray(Number(offset), Number(offset + size)),
  };
}

const typeCache = new Map();
function typeFor(schema) {
  const key = `${schema.id}:${schema.name}`;
  if (!typeCache.has(key)) {
    expect(schema.encoding === "protobuf", `schema ${schema.name} encoding is ${schema.encoding}`);
    const set = descriptor.FileDescriptorSet.decode(schema.data);
    const root = protobuf.Root.fromDescriptor(set);
    typeCache.set(key, root.lookupType(schema.name));
  }
  return typeCache.get(key);
}

function stampNs(timestamp) {
  return BigInt(timestamp.seconds?.toString() ?? "0") * 1000000000n + BigInt(timestamp.nanos ?? 0);
}

async function checkFile(dir, expected) {
  const name = expected.file.split("/").pop();
  const bytes = new Uint8Array(await readFile(`${dir}/${name}`));
  const reader = await McapIndexedReader.Initialize({
    readable: readableOf(bytes),
    decompressHandlers,
  }); // throws on a summary CRC mismatch

  // Data section CRC: every byte from the magic up to the data-end record.
  expect(reader.dataSectionCrc !== undefined, `${name}: no data section CRC`);
  expect(
    crc32(bytes.subarray(0, Number(reader.dataEndOffset))) === reader.dataSectionCrc,
    `${name}: data section CRC does not match`,
  );
  expect(reader.footer.summaryCrc !== 0, `${name}: no summary CRC`);
  expect(reader.header.profile === "x-tankside-1", `${name}: profile ${reader.header.profile}`);

  const stats = reader.statistics;
  expect(stats !== undefined, `${name}: no statistics`);
  expect(stats.messageCount === BigInt(expected.messages),
         `${name}: ${stats.messageCount} messages, expected ${expected.messages}`);
  const topicOf = new Map([...reader.channelsById.values()].map((c) => [c.id, c.topic]));
  for (const [channelId, count] of stats.channelMessageCounts) {
    const topic = topicOf.get(channelId);
    expect(BigInt(expected.counts[topic] ?? -1) === count,
           `${name}: ${topic} has ${count} messages, expected ${expected.counts[topic]}`);
  }
  for (const chunk of reader.chunkIndexes) {
    expect(chunk.compression === expected.compression,
           `${name}: chunk compression '${chunk.compression}', expected '${expected.compression}'`);
  }
  expect(reader.chunkIndexes.length > 1, `${name}: expected several chunks`);

  const metadataNames = reader.metadataIndexes.map((m) => m.name);
  for (const wanted of expected.metadata) {
    expect(metadataNames.includes(wanted), `${name}: metadata ${wanted} missing`);
  }
  for await (const m of reader.readMetadata({ name: "tankside.vehicle" })) {
    expect(m.metadata.get("name") === "conformance vehicle", `${name}: vehicle metadata`);
  }

  let count = 0;
  let previous = 0n;
  let headingIndex = 0;
  let imageIndex = 0;
  for await (const message of reader.readMessages({ validateCrcs: true })) {
    count++;
    expect(message.logTime >= previous, `${name}: log times go backwards`);
    previous = message.logTime;
    const channel = reader.channelsById.get(message.channelId);
    const schema = reader.schemasById.get(channel.schemaId);
    expect(channel.messageEncoding === "protobuf", `${name}: encoding ${channel.messageEncoding}`);
    const decoded = typeFor(schema).decode(message.data);
    if (channel.topic === "/compass/heading") {
      const want = expected.headings[headingIndex++];
      expect(schema.name === "tankside.Heading", `${name}: heading schema ${schema.name}`);
      expect(message.logTime === BigInt(want.log_time), `${name}: heading log time`);
      expect(stampNs(decoded.timestamp) === BigInt(want.capture_ns), `${name}: heading capture`);
      expect(message.publishTime === BigInt(want.capture_ns), `${name}: heading publish time`);
      expect(message.sequence === want.sequence, `${name}: heading sequence`);
      expect(decoded.heading_rad === want.heading_rad,
             `${name}: heading ${decoded.heading_rad}, expected ${want.heading_rad}`);
      expect(decoded.sigma_rad === want.sigma_rad, `${name}: heading sigma`);
    } else if (channel.topic === "/forward_camera/image") {
      const want = expected.images[imageIndex++];
      expect(schema.name === "foxglove.CompressedImage", `${name}: image schema ${schema.name}`);
      expect(message.logTime === BigInt(want.log_time), `${name}: image log time`);
      expect(stampNs(decoded.timestamp) === BigInt(want.capture_ns), `${name}: image capture`);
      expect(decoded.format === "jpeg", `${name}: image format ${decoded.format}`);
      expect(decoded.frame_id === "forward_camera", `${name}: image frame ${decoded.frame_id}`);
      expect(decoded.data[0] === 0xff && decoded.data[1] === 0xd8, `${name}: not a JPEG`);
    } else if (channel.topic === "/pilot/command") {
      expect(decoded.surge === expected.pilot.surge && decoded.sway === expected.pilot.sway &&
             decoded.yaw_rate === expected.pilot.yaw_rate, `${name}: pilot command`);
    } else if (channel.topic === "/station/parameter_change") {
      expect(decoded.name === expected.parameter_change.name &&
             decoded.value === expected.parameter_change.value, `${name}: parameter change`);
    } else if (channel.topic === "/forward_camera/calibration") {
      expect(schema.name === "foxglove.CameraCalibration" && decoded.width === 64,
             `${name}: calibration`);
    }
  }
  expect(count === expected.messages, `${name}: read ${count} messages`);
  expect(headingIndex === expected.headings.length, `${name}: read ${headingIndex} headings`);
  expect(imageIndex === expected.images.length, `${name}: read ${imageIndex} images`);

  // A second, independent pass: the streaming reader walks every record from the start and
  // checks each chunk's CRC.
  const stream = new McapStreamReader({ decompressHandlers, validateCrcs: true });
  stream.append(bytes);
  let streamed = 0;
  let sawFooter = false;
  for (let record; (record = stream.nextRecord()); ) {
    if (record.type === "Message") streamed++;
    if (record.type === "Footer") sawFooter = true;
  }
  expect(stream.done(), `${name}: stream reader did not reach the end`);
  expect(sawFooter, `${name}: stream reader saw no footer`);
  expect(streamed === expected.messages, `${name}: stream reader read ${streamed} messages`);
  console.log(`${name}: ${count} messages checked`);
}

async function check(dir) {
  const expected = JSON.parse(await readFile(`${dir}/expected.json`, "utf8"));
  for (const file of expected.files) await checkFile(dir, file);
}

// 10 headings through the schema Tankside embeds, 3 JSON notes and a metadata record.
async function writeLog(path, chunked, schemaSource) {
  const source = await McapIndexedReader.Initialize({
    readable: readableOf(new Uint8Array(await readFile(schemaSource))),
    decompressHandlers,
  });
  const headingSchema = [...source.schemasById.values()].find((s) => s.name === "tankside.Heading");
  const Heading = typeFor(headingSchema);

  const chunks = [];
  let position = 0n;
  const writable = {
    position: () => position,
    write: async (buffer) => {
      chunks.push(buffer.slice());
      position += BigInt(buffer.byteLength);
    },
  };
  const writer = new McapWriter({ writable, useChunks: chunked, chunkSize: 200 });
  await writer.start({ profile: "", library: "@mcap/core conformance" });
  const schemaId = await writer.registerSchema({
    name: "tankside.Heading",
    encoding: "protobuf",
    data: headingSchema.data,
  });
  const headingChannel = await writer.registerChannel({
    topic: "/compass/heading", messageEncoding: "protobuf", schemaId, metadata: new Map(),
  });
  const noteChannel = await writer.registerChannel({
    topic: "/js/note", messageEncoding: "json", schemaId: 0, metadata: new Map(),
  });
  await writer.addMetadata({ name: "js", metadata: new Map([["writer", "@mcap/core"]]) });
  for (let i = 0; i < 10; i++) {
    const captureNs = BigInt(100 + i) * 1000000000n + 500000000n;
    const data = Heading.encode(Heading.create({
      timestamp: { seconds: 100 + i, nanos: 500000000 },
      heading_rad: i * 0.25 - 1,
      sigma_rad: 0.01,
    })).finish();
    await writer.addMessage({
      channelId: headingChannel, sequence: i, logTime: captureNs + 100000000n,
      publishTime: captureNs, data,
    });
    if (i % 4 === 1) {
      const n = (i - 1) / 4;
      await writer.addMessage({
        channelId: noteChannel, sequence: n, logTime: captureNs + 200000000n,
        publishTime: captureNs, data: new TextEncoder().encode(JSON.stringify({ n })),
      });
    }
  }
  await writer.end();
  await writeFile(path, Buffer.concat(chunks));
  console.log(`${path}: written by @mcap/core (${chunked ? "chunked" : "unchunked"})`);
}

// A log Tankside recorded from a live link, read whole: every message through both readers
// and decoded by its embedded schema; per topic the count and the rate over capture stamps.
// With --min-rate TOPIC=HZ (repeatable), a topic below that rate fails the check.
async function summary(path, minimumRates, minimumSpan) {
  const bytes = new Uint8Array(await readFile(path));
  const reader = await McapIndexedReader.Initialize({ readable: readableOf(bytes), decompressHandlers });
  const topics = {};
  let count = 0;
  for await (const message of reader.readMessages()) {
    count++;
    const channel = reader.channelsById.get(message.channelId);
    const schema = reader.schemasById.get(channel.schemaId);
    const decoded = typeFor(schema).decode(message.data);
    const t = (topics[channel.topic] ??= { messages: 0, first_ns: null, last_ns: null, first_log: null, last_log: null });
    t.messages++;
    if (t.first_log === null || message.logTime < t.first_log) t.first_log = message.logTime;
    if (t.last_log === null || message.logTime > t.last_log) t.last_log = message.logTime;
    const stamp = decoded.timestamp ? stampNs(decoded.timestamp) : message.publishTime;
    if (t.first_ns === null || stamp < t.first_ns) t.first_ns = stamp;
    if (t.last_ns === null || stamp > t.last_ns) t.last_ns = stamp;
  }
  expect(BigInt(count) === reader.statistics.messageCount,
         `${path}: read ${count} messages, the summary says ${reader.statistics.messageCount}`);
  const stream = new McapStreamReader({ decompressHandlers, validateCrcs: true });
  stream.append(bytes);
  let streamed = 0;
  for (let record; (record = stream.nextRecord()); ) if (record.type === "Message") streamed++;
  expect(stream.done(), `${path}: stream reader did not reach the end`);
  expect(streamed === count, `${path}: stream reader read ${streamed} messages, indexed ${count}`);
  const result = { file: path, messages: count, topics: {} };
  for (const [topic, t] of Object.entries(topics)) {
    const span_s = Number(t.last_ns - t.first_ns) * 1e-9;
    const received_s = Number(t.last_log - t.first_log) * 1e-9;
    result.topics[topic] = {
      messages: t.messages,
      span_s,
      rate_hz: span_s > 0 ? (t.messages - 1) / span_s : 0,
      received_rate_hz: received_s > 0 ? (t.messages - 1) / received_s : 0,
    };
  }
  // Both clocks: the capture stamps (the camera's rate) and the station's receive times.
  for (const [topic, hz] of minimumRates) {
    const rate = result.topics[topic]?.rate_hz ?? 0;
    const received = result.topics[topic]?.received_rate_hz ?? 0;
    expect(rate >= hz, `${path}: ${topic} captured at ${rate.toFixed(2)} Hz, expected at least ${hz}`);
    expect(received >= hz, `${path}: ${topic} received at ${received.toFixed(2)} Hz, expected at least ${hz}`);
    const span = result.topics[topic]?.span_s ?? 0;
    expect(span >= minimumSpan, `${path}: ${topic} spans ${span.toFixed(2)} s, expected at least ${minimumSpan}`);
  }
  console.log(JSON.stringify(result));
}

const [mode, target, extra, schemaSource] = process.argv.slice(2);
if (mode === "check") {
  await check(target);
} else if (mode === "summary") {
  const rates = [];
  let span = 0;
  const args = process.argv.slice(4);
  for (let i = 0; i + 1 < args.length; i += 2) {
    if (args[i] === "--min-span") {
      span = Number(args[i + 1]);
      continue;
    }
    if (args[i] !== "--min-rate") throw new Error(`unknown option ${args[i]}`);
    const [topic, hz] = args[i + 1].split("=");
    rates.push([topic, Number(hz)]);
  }
  await summary(target, rates, span);
} else if (mode === "write") {
  await writeLog(target, extra !== "--unchunked", schemaSource);
} else {
  console.error("usage: node conformance.mjs check DIR | write FILE --chunked|--unchunked SCHEMA_SOURCE.mcap |\n" +
                "       summary FILE [--min-rate TOPIC=HZ]... [--min-span S]");
  process.exit(2);
}
if (failures > 0) {
  console.error(`${failures} check(s) failed`);
  process.exit(1);
}
