// Independent check of a rotamag recording (tests/integration/record_replay_test.cpp runs it): @mcap/core (the
// MCAP project's own TypeScript reader) reads the file twice, streamed with every CRC checked and indexed
// through the summary; every channel's omgidl schema is parsed by @foxglove/omgidl-parser and every message
// decoded by @foxglove/omgidl-serialization (what Foxglove uses), then re-encoded: the bytes must equal the
// recorded payload, so each field's type, alignment and length agree with the schema.
//
// usage: node check_recording.mjs FILE [--dump TOPIC]...
// stdout: one JSON object {channels: {topic: {schema, count, dumped: [...]}}, statistics, metadata}; exit 1 on
// the first problem (stderr says what).
import { readFileSync } from "node:fs";
import { McapIndexedReader, McapStreamReader } from "@mcap/core";
import { parseIDL } from "@foxglove/omgidl-parser";
import { MessageReader, MessageWriter } from "@foxglove/omgidl-serialization";

const args = process.argv.slice(2);
if (args.length < 1) {
  console.error("usage: node check_recording.mjs FILE [--dump TOPIC]...");
  process.exit(2);
}
const file = args[0];
const dump = new Set();
for (let i = 1; i < args.length; ++i) {
  if (args[i] === "--dump" && i + 1 < args.length) dump.add(args[++i]);
  else {
    console.error(`unknown argument ${args[i]}`);
    process.exit(2);
  }
}

function fail(message) {
  console.error(`check_recording: ${message}`);
  process.exit(1);
}

// JSON of decoded values: BigInt as a decimal string, typed arrays (octet sequences) by length only.
function plain(v) {
  if (typeof v === "bigint") return v.toString();
  if (ArrayBuffer.isView(v)) return { typed_array_length: v.length };
  if (Array.isArray(v)) return v.map(plain);
  if (v && typeof v === "object") return Object.fromEntries(Object.entries(v).map(([k, x]) => [k, plain(x)]));
  return v;
}

const bytes = readFileSync(file);

// 1. Streamed, CRCs validated: every record of the file, in order, to the trailing magic.
const stream = new McapStreamReader({ validateCrcs: true });
stream.append(bytes);
const streamed = { schemas: new Map(), channels: new Map(), messages: new Map(), chunks: 0, metadata: [] };
for (let r; (r = stream.nextRecord()); ) {
  if (r.type === "Schema") streamed.schemas.set(r.id, r);
  else if (r.type === "Channel") streamed.channels.set(r.id, r);
  else if (r.type === "Message") streamed.messages.set(r.channelId, (streamed.messages.get(r.channelId) ?? 0) + 1);
  else if (r.type === "Metadata") streamed.metadata.push(r);
}
if (!stream.done()) fail("the stream reader did not reach a valid footer");

// 2. Indexed: summary, chunk indexes, message indexes.
const readable = {
  size: async () => BigInt(bytes.length),
  read: async (offset, size) => new Uint8Array(bytes.buffer, bytes.byteOffset + Number(offset), Number(size)),
};
const indexed = await McapIndexedReader.Initialize({ readable });
if (!indexed.statistics) fail("no Statistics record in the summary");
if (indexed.chunkIndexes.length === 0) fail("no chunk indexes in the summary");

const out = { channels: {}, statistics: {}, metadata: {} };
out.statistics = {
  messageCount: indexed.statistics.messageCount.toString(),
  channelCount: indexed.statistics.channelCount,
  chunkCount: indexed.statistics.chunkCount,
  metadataCount: indexed.statistics.metadataCount,
};
for (const m of streamed.metadata) out.metadata[m.name] = Object.fromEntries(m.metadata);
if (indexed.statistics.metadataCount !== streamed.metadata.length) fail("statistics metadata count differs");
if (indexed.channelsById.size !== streamed.channels.size) fail("summary and data section list different channels");

const decoders = new Map();
for (const [id, channel] of indexed.channelsById) {
  const schema = indexed.schemasById.get(channel.schemaId);
  if (!schema) fail(`channel ${channel.topic} has no schema`);
  if (schema.encoding !== "omgidl") fail(`channel ${channel.topic}: schema encoding ${schema.encoding}, not omgidl`);
  if (channel.messageEncoding !== "cdr") fail(`channel ${channel.topic}: message encoding ${channel.messageEncoding}`);
  const text = new TextDecoder().decode(schema.data);
  let definitions;
  try {
    definitions = parseIDL(text);
  } catch (e) {
    fail(`schema ${schema.name} of ${channel.topic} does not parse: ${e.message}`);
  }
  decoders.set(id, {
    reader: new MessageReader(schema.name, definitions),
    writer: new MessageWriter(schema.name, definitions),
  });
  const counted = streamed.messages.get(id) ?? 0;
  const stat = indexed.statistics.channelMessageCounts.get(id) ?? 0n;
  if (BigInt(counted) !== stat) fail(`${channel.topic}: ${counted} messages streamed, statistics say ${stat}`);
  out.channels[channel.topic] = { schema: schema.name, count: 0, metadata: Object.fromEntries(channel.metadata), dumped: [] };
}

let total = 0n;
let last = -1n;
for await (const m of indexed.readMessages({ validateCrcs: true })) {
  const channel = indexed.channelsById.get(m.channelId);
  const entry = out.channels[channel.topic];
  const d = m.data;
  if (d.length < 4) fail(`${channel.topic} message ${entry.count}: ${d.length} bytes, no encapsulation header`);
  // RTPS SerializedPayload: encapsulation kind (0x0000 CDR_BE / 0x0001 CDR_LE), then 2 option bytes.
  if (d[0] !== 0 || (d[1] !== 0 && d[1] !== 1)) fail(`${channel.topic}: encapsulation ${d[0]},${d[1]} is not plain CDR`);
  if (m.logTime < last) fail(`${channel.topic}: log times go back (${m.logTime} after ${last})`);
  last = m.logTime;
  const { reader, writer } = decoders.get(m.channelId);
  let value;
  try {
    value = reader.readMessage(d);
  } catch (e) {
    fail(`${channel.topic} message ${entry.count} does not decode against ${reader.rootDefinitionName ?? "its schema"}: ${e.message}`);
  }
  const again = writer.writeMessage(value);
  // The writer emits the little-endian CDR header; compare the data after the 4-byte header.
  const a = d.subarray(4), b = again.subarray(4);
  if (d[1] !== 1) fail(`${channel.topic}: big-endian payloads are not re-encoded by this check`);
  // Fast DDS pads a payload with zeros to a multiple of 4 bytes (RTPS submessage alignment); nothing else may
  // follow the data.
  const padding = a.length - b.length;
  const padded = padding >= 0 && padding < 4 && d.length % 4 === 0 && a.subarray(b.length).every((x) => x === 0);
  if (!padded || !b.every((x, i) => x === a[i])) {
    fail(`${channel.topic} message ${entry.count}: re-encoded ${b.length} bytes differ from the recorded ${a.length}`);
  }
  if (dump.has(channel.topic)) entry.dumped.push({ logTime: m.logTime.toString(), publishTime: m.publishTime.toString(), sequence: m.sequence, value: plain(value) });
  entry.count += 1;
  total += 1n;
}
if (total !== indexed.statistics.messageCount) fail(`indexed read gave ${total} messages, statistics say ${indexed.statistics.messageCount}`);
console.log(JSON.stringify(out));
