// Watches `engrais-sim --live --record` with the Foxglove WebSocket client library, as Foxglove
// does, on loopback: lists the channels, decodes /front/scan with the ROS 2 CDR decoder and
// compares it with the same scan in the run's own recording, reads the scene, and checks that
// clients sending garbage are disconnected while the watching client and the run carry on.
// ENGRAIS_SIM names the engrais-sim binary, ENGRAIS_OUT a scratch folder (CTest sets both).
import assert from "node:assert/strict";
import { spawn } from "node:child_process";
import { mkdirSync, readFileSync } from "node:fs";
import net from "node:net";
import { join } from "node:path";
import { test } from "node:test";

import { parse as parseMessageDefinition } from "@foxglove/rosmsg";
import rosmsg2 from "@foxglove/rosmsg2-serialization";
import wsProtocol from "@foxglove/ws-protocol";
import mcap from "@mcap/core";
import WebSocket from "ws";

// CommonJS packages: their exports come through the default import.
const { MessageReader } = rosmsg2;
const { McapIndexedReader, McapStreamReader } = mcap;
const { FoxgloveClient } = wsProtocol.default ?? wsProtocol;
const sim = process.env.ENGRAIS_SIM;
const out = process.env.ENGRAIS_OUT;
assert.ok(sim && out, "ENGRAIS_SIM and ENGRAIS_OUT must be set");
mkdirSync(out, { recursive: true });
const recording = join(out, "live.mcap");

function startSim() {
  const child = spawn(sim, ["--field", "engrais1", "--max-time", "16", "--live", "--port", "0",
                            "--rate", "4", "--record", recording, "--out", join(out, "run")],
                      { stdio: ["ignore", "pipe", "pipe"] });
  let stderr = "";
  let stdout = "";
  child.stdout.on("data", (d) => (stdout += d));
  const port = new Promise((resolve, reject) => {
    child.stderr.on("data", (d) => {
      stderr += d;
      const m = /ws:\/\/127\.0\.0\.1:(\d+)/.exec(stderr);
      if (m) resolve(Number(m[1]));
    });
    child.on("exit", (code) => reject(new Error(`engrais-sim exited (${code}) before listening:\n${stderr}`)));
  });
  const exit = new Promise((resolve) => child.on("exit", (code) => resolve({ code, stdout, stderr })));
  return { child, port, exit };
}

function withTimeout(promise, ms, what) {
  let timer;
  const expired = new Promise((_, reject) => {
    timer = setTimeout(() => reject(new Error(`timed out after ${ms} ms waiting for ${what}`)), ms);
  });
  return Promise.race([promise, expired]).finally(() => clearTimeout(timer));
}

// @foxglove/rosmsg reads builtin_interfaces/Time as its own time type: {sec, nsec}.
const stampKey = ({ sec, nsec, nanosec }) => `${sec}.${nsec ?? nanosec}`;

function readerFor(channel) {
  assert.equal(channel.schemaEncoding, "ros2msg");
  return new MessageReader(parseMessageDefinition(channel.schema, { ros2: true }));
}

// A raw WebSocket that speaks the subprotocol and then sends `frame`; resolves with the close code.
function garbageClient(port, frame, binary) {
  return new Promise((resolve, reject) => {
    const ws = new WebSocket(`ws://127.0.0.1:${port}`, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]);
    ws.on("open", () => ws.send(frame, { binary }));
    ws.on("close", (code) => resolve(code));
    ws.on("error", reject);
  });
}

// Not a WebSocket handshake at all: the server must hang up.
function rawTcpGarbage(port) {
  return new Promise((resolve) => {
    const socket = net.connect(port, "127.0.0.1", () => socket.write("\x00\xffGARBAGE\r\n\r\n"));
    socket.on("close", () => resolve(true));
    socket.on("error", () => {});
  });
}

test("a Foxglove client watches a live simulated run", { timeout: 60000 }, async () => {
  const run = startSim();
  const port = await withTimeout(run.port, 20000, "the bridge to listen");
  const client = new FoxgloveClient({
    ws: new WebSocket(`ws://127.0.0.1:${port}`, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]),
  });
  const serverInfo = new Promise((resolve) => client.on("serverInfo", resolve));
  const channels = new Promise((resolve) => client.on("advertise", resolve));
  let times = 0;
  client.on("time", () => ++times);

  const info = await withTimeout(serverInfo, 5000, "serverInfo");
  assert.ok(info.capabilities.includes("time"));
  const advertised = await withTimeout(channels, 5000, "advertise");
  const byTopic = new Map(advertised.map((c) => [c.topic, c]));
  const scan = byTopic.get("/front/scan");
  assert.ok(scan, `no /front/scan among ${[...byTopic.keys()]}`);
  assert.equal(scan.encoding, "cdr");
  assert.equal(scan.schemaName, "sensor_msgs/msg/LaserScan");
  for (const topic of ["/back/scan", "/front/lines", "/nav/selection", "/nav/state"])
    assert.ok(byTopic.has(topic), `no ${topic}`);
  const scene = byTopic.get("/foxglove/scene");
  assert.equal(scene.encoding, "json");
  assert.equal(scene.schemaName, "foxglove.SceneUpdate");

  const scanReader = readerFor(scan);
  const scanSub = client.subscribe(scan.id);
  const sceneSub = client.subscribe(scene.id);
  const scans = [];
  const entities = new Map();
  const enough = new Promise((resolve) => {
    client.on("message", ({ subscriptionId, data }) => {
      if (subscriptionId === scanSub) scans.push(scanReader.readMessage(data));
      if (subscriptionId === sceneSub) {
        const update = JSON.parse(new TextDecoder().decode(data));
        for (const e of update.entities) entities.set(e.id, e);
      }
      if (scans.length >= 20 && entities.has("/nav/selection/rows") && entities.has("/nav/state/robot"))
        resolve();
    });
  });
  await withTimeout(enough, 20000, "20 scans and the scene");

  // Garbage from three other clients: each one is disconnected.
  assert.equal(await withTimeout(garbageClient(port, "this is not JSON {", false), 5000, "close"), 1008);
  assert.equal(await withTimeout(garbageClient(port, Buffer.from([1, 2, 3, 4, 5]), true), 5000, "close"), 1008);
  assert.ok(await withTimeout(rawTcpGarbage(port), 5000, "hang-up"));
  // The watching client is unharmed and the run goes on.
  const before = scans.length;
  await withTimeout(new Promise((resolve) => {
    const poll = setInterval(() => { if (scans.length >= before + 10) { clearInterval(poll); resolve(); } }, 20);
  }), 10000, "scans after the garbage");
  client.close();
  const result = await withTimeout(run.exit, 40000, "engrais-sim to finish");
  assert.equal(result.code, 0, result.stderr);
  assert.ok(times > 10, `only ${times} time messages`);

  // Scene content: rows coloured found/predicted, the robot with its wheels, the state as text.
  const rows = entities.get("/nav/selection/rows");
  assert.equal(rows.frame_id, "base_link");
  assert.ok(rows.lines.length >= 2);
  const robot = entities.get("/nav/state/robot");
  assert.equal(robot.cylinders.length, 2);
  assert.ok(entities.get("/nav/state/lane").texts[0].text.length > 0);
  assert.ok([...entities.keys()].some((id) => id.endsWith("/lines")));

  // Each scan the client decoded is, range for range, the scan the graph published and recorded.
  const recorded = new Map();
  const mcap = new McapStreamReader({ validateCrcs: true });
  mcap.append(readFileSync(recording));
  const channelTopic = new Map();
  let record;
  let recordedReader;
  while ((record = mcap.nextRecord())) {
    if (record.type === "Channel") channelTopic.set(record.id, record.topic);
    if (record.type === "Schema" && record.name === "sensor_msgs/msg/LaserScan")
      recordedReader = new MessageReader(parseMessageDefinition(new TextDecoder().decode(record.data), { ros2: true }));
    if (record.type === "Message" && channelTopic.get(record.channelId) === "/front/scan") {
      const m = recordedReader.readMessage(record.data);
      recorded.set(stampKey(m.header.stamp), m);
    }
  }
  assert.ok(recorded.size > 500, `only ${recorded.size} distinct scans in the recording`);
  for (const s of scans) {
    const twin = recorded.get(stampKey(s.header.stamp));
    assert.ok(twin, "a live scan that the recording does not hold");
    assert.equal(s.header.frame_id, "sick_front_link");
    assert.equal(s.ranges.length, 360);
    assert.deepEqual(Array.from(s.ranges), Array.from(twin.ranges));
  }
  assert.match(result.stderr, /clients refused/);
});
