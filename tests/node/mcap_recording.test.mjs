// Reads a recording made by `engrais-sim --record` with the reference MCAP library and the ROS 2
// CDR decoder, as Foxglove and rosbag2 would. ENGRAIS_MCAP names the file (CTest sets it).
import assert from "node:assert/strict";
import { open, readFile } from "node:fs/promises";
import { test } from "node:test";

import { parse as parseMessageDefinition } from "@foxglove/rosmsg";
import rosmsg2 from "@foxglove/rosmsg2-serialization";
import mcap from "@mcap/core";

// CommonJS packages: their exports come through the default import.
const { MessageReader } = rosmsg2;
const { McapIndexedReader, McapStreamReader } = mcap;
const file = process.env.ENGRAIS_MCAP;
assert.ok(file, "ENGRAIS_MCAP must name the recording to read");

function fileReadable(handle) {
  return {
    size: async () => BigInt((await handle.stat()).size),
    read: async (offset, size) => {
      const buffer = new Uint8Array(Number(size));
      const { bytesRead } = await handle.read(buffer, 0, Number(size), Number(offset));
      assert.equal(bytesRead, Number(size), "short read");
      return buffer;
    },
  };
}

function readerFor(schema) {
  assert.equal(schema.encoding, "ros2msg");
  const text = new TextDecoder().decode(schema.data);
  return new MessageReader(parseMessageDefinition(text, { ros2: true }));
}

test("the stream reader accepts every record and the counts agree with the summary", async () => {
  const bytes = await readFile(file);
  const reader = new McapStreamReader({ validateCrcs: true });
  reader.append(bytes);
  const counts = new Map();
  const perChannel = new Map();
  let record;
  while ((record = reader.nextRecord())) {
    counts.set(record.type, (counts.get(record.type) ?? 0) + 1);
    if (record.type === "Message")
      perChannel.set(record.channelId, (perChannel.get(record.channelId) ?? 0) + 1);
  }
  assert.ok(reader.done(), "bytes left after the footer");
  assert.equal(counts.get("Header"), 1);
  assert.equal(counts.get("Footer"), 1);
  assert.equal(counts.get("DataEnd"), 1);
  assert.equal(counts.get("Statistics"), 1);
  assert.ok(counts.get("Chunk") === undefined, "chunks are unpacked by the reader, not returned");
  assert.ok(counts.get("MessageIndex") >= 1);
  assert.ok(counts.get("ChunkIndex") >= 1);

  const indexed = await McapIndexedReader.Initialize({ readable: fileReadable(await open(file)) });
  assert.equal(indexed.header.profile, "ros2");
  const stats = indexed.statistics;
  assert.ok(stats, "no Statistics record");
  assert.equal(Number(stats.messageCount), counts.get("Message"));
  assert.equal(stats.chunkCount, indexed.chunkIndexes.length);
  assert.ok(stats.chunkCount >= 1);
  for (const [channelId, n] of perChannel) {
    assert.equal(Number(stats.channelMessageCounts.get(channelId)), n, `channel ${channelId}`);
  }
  // The indexed read (chunk indexes and message indexes) yields the same messages in time order.
  let indexedCount = 0;
  let last = -1n;
  for await (const message of indexed.readMessages()) {
    assert.ok(message.logTime >= last, "messages out of log-time order");
    last = message.logTime;
    ++indexedCount;
  }
  assert.equal(indexedCount, counts.get("Message"));
});

test("channels are ROS 2 topics with ros2msg schemas, cdr encoding and QoS metadata", async () => {
  const indexed = await McapIndexedReader.Initialize({ readable: fileReadable(await open(file)) });
  const byTopic = new Map([...indexed.channelsById.values()].map((c) => [c.topic, c]));
  const expected = {
    "/front/scan": "sensor_msgs/msg/LaserScan",
    "/back/scan": "sensor_msgs/msg/LaserScan",
    "/front/lines": "engrais_msgs/msg/LineSet",
    "/nav/selection": "engrais_msgs/msg/RowSelection",
    "/nav/state": "engrais_msgs/msg/NavState",
  };
  for (const [topic, type] of Object.entries(expected)) {
    const channel = byTopic.get(topic);
    assert.ok(channel, `no channel for ${topic}`);
    assert.equal(channel.messageEncoding, "cdr");
    assert.ok(channel.metadata.get("offered_qos_profiles").includes("reliability:"));
    const schema = indexed.schemasById.get(channel.schemaId);
    assert.equal(schema.name, type);
    assert.equal(schema.encoding, "ros2msg");
  }
  let metadataRecords = 0;
  for await (const m of indexed.readMetadata({ name: "engrais" })) {
    assert.equal(m.metadata.get("clock"), "virtual");
    ++metadataRecords;
  }
  assert.equal(metadataRecords, 1);
});

test("every channel decodes with its schema; a scan decodes to the simulated lidar's ranges", async () => {
  const indexed = await McapIndexedReader.Initialize({ readable: fileReadable(await open(file)) });
  const decoded = new Map();
  for await (const message of indexed.readMessages()) {
    const channel = indexed.channelsById.get(message.channelId);
    if (decoded.has(channel.topic)) continue;
    const reader = readerFor(indexed.schemasById.get(channel.schemaId));
    decoded.set(channel.topic, reader.readMessage(message.data));
  }
  assert.ok(decoded.size >= 10, `only ${decoded.size} topics carried messages`);
  const scan = decoded.get("/front/scan");
  assert.equal(scan.header.frame_id, "sick_front_link");
  assert.equal(scan.ranges.length, 360);
  assert.ok(Math.abs(scan.angle_min + Math.PI / 2) < 1e-6, `angle_min ${scan.angle_min}`);
  assert.ok(Math.abs(scan.range_max - 4.0) < 1e-6);
  const hits = Array.from(scan.ranges).filter((r) => r >= scan.range_min && r <= scan.range_max);
  assert.ok(hits.length > 10, `only ${hits.length} returns in the first scan`);
  const selection = decoded.get("/nav/selection");
  assert.ok(Array.isArray(selection.lines));
  assert.equal(typeof selection.status, "number");
  const state = decoded.get("/nav/state");
  assert.equal(typeof state.state, "number");
});

// A state or status is an integer; the schema's constants give its name, as Foxglove shows it.
test("the state and status values are named by their schemas' constants", async () => {
  const indexed = await McapIndexedReader.Initialize({ readable: fileReadable(await open(file)) });
  const names = new Map();  // topic -> (value -> constant name)
  const seen = new Map();   // topic -> values decoded
  const field = { "/nav/state": "state", "/nav/selection": "status" };
  for await (const message of indexed.readMessages({ topics: Object.keys(field) })) {
    const channel = indexed.channelsById.get(message.channelId);
    const schema = indexed.schemasById.get(channel.schemaId);
    if (!names.has(channel.topic)) {
      const text = new TextDecoder().decode(schema.data);
      const own = parseMessageDefinition(text, { ros2: true })[0].definitions;
      names.set(channel.topic, new Map(own.filter((d) => d.isConstant).map((d) => [d.value, d.name])));
      seen.set(channel.topic, new Set());
    }
    seen.get(channel.topic).add(readerFor(schema).readMessage(message.data)[field[channel.topic]]);
  }
  const stateNames = [...seen.get("/nav/state")].map((v) => names.get("/nav/state").get(v));
  assert.ok(stateNames.includes("FORWARD"), `states seen: ${stateNames}`);
  for (const name of stateNames) assert.ok(name, "a state value without a constant");
  const statusNames = [...seen.get("/nav/selection")].map((v) => names.get("/nav/selection").get(v));
  assert.ok(statusNames.includes("TRACKING"), `statuses seen: ${statusNames}`);
});
