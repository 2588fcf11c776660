#!/usr/bin/env node
// Independent MCAP reader for legd's tests: summarises (and optionally decodes)
// an MCAP file with the reference TypeScript implementation, so the C++ writer
// is checked by code that shares nothing with it.
//
//   node mcap_summary.mjs FILE.mcap [--decode]
//
// Prints one JSON object on stdout. Exit 0 once at least the Header was read
// (damage is reported in "problems", not by the exit code); exit 2 with a
// message on stderr for a usage error or a file that is not MCAP at all.
import { open } from "node:fs/promises";
import { McapIndexedReader, McapStreamReader, hasMcapPrefix } from "@mcap/core";
import { loadDecompressHandlers } from "@mcap/support";
import protobuf from "protobufjs";
// Imported for its side effect too: it adds Root.fromDescriptor to protobufjs.
import descriptor from "protobufjs/ext/descriptor/index.js";

const SAMPLE_ARRAY_MAX = 8;
const STREAM_PIECE = 1 << 20;

function fail(msg) {
  process.stderr.write(`mcap_summary: ${msg}\n`);
  process.exit(2);
}

// Short reads would silently hand zeros to the parser; a truncated file must
// fail loudly on the indexed path so that we fall back to streaming.
async function readExactly(fh, offset, length) {
  const buf = new Uint8Array(length);
  let done = 0;
  while (done < length) {
    const { bytesRead } = await fh.read(buf, done, length - done, offset + done);
    if (bytesRead === 0) throw new Error(`short read at offset ${offset + done}`);
    done += bytesRead;
  }
  return buf;
}

// JSON-friendly copy of a decoded sample: repeated fields (and bytes, which
// toObject turns into arrays) are cut so one camera frame cannot flood stdout.
function shrink(value) {
  if (Array.isArray(value)) return value.slice(0, SAMPLE_ARRAY_MAX).map(shrink);
  if (value === null || typeof value !== "object") return value;
  const out = {};
  for (const [key, v] of Object.entries(value)) {
    out[key] = shrink(v);
    if (Array.isArray(v) && v.length > SAMPLE_ARRAY_MAX) out[`${key}__length`] = v.length;
  }
  return out;
}

// Accumulates what either reader sees, so both paths report identically.
class Summary {
  constructor(decode) {
    this.decode = decode;
    this.header = this.statistics = undefined;
    this.schemas = new Map();
    this.channels = new Map(); // id -> { channel, count, first, last, and decode state }
    this.compressions = new Set();
    this.messageCount = 0;
    this.problems = [];
  }

  addSchema(s) { this.schemas.set(s.id, s); }

  addChannel(c) {
    if (!this.channels.has(c.id)) this.channels.set(c.id, { channel: c, count: 0 });
  }

  addMessage(m) {
    const ch = this.channels.get(m.channelId);
    if (!ch) { this.problems.push(`message on unknown channel ${m.channelId}`); return; }
    this.messageCount++;
    ch.count++;
    if (ch.first === undefined || m.logTime < ch.first) ch.first = m.logTime;
    if (ch.last === undefined || m.logTime > ch.last) ch.last = m.logTime;
    if (this.decode) this.#decodeMessage(ch, m.data);
  }

  #decodeMessage(ch, data) {
    const schema = this.schemas.get(ch.channel.schemaId);
    if (schema?.encoding !== "protobuf") return;
    if (ch.type === undefined) {
      ch.decoded = ch.decodeErrors = 0;
      try {
        const root = protobuf.Root.fromDescriptor(descriptor.FileDescriptorSet.decode(schema.data));
        ch.type = root.lookupType(schema.name);
      } catch (e) {
        ch.type = null;
        this.problems.push(`channel ${ch.channel.id} (${ch.channel.topic}): cannot load schema ${schema.name}: ${e.message}`);
      }
    }
    if (!ch.type) { ch.decodeErrors++; return; }
    try {
      const msg = ch.type.decode(data);
      if (ch.decoded++ === 0) {
        ch.sample = shrink(ch.type.toObject(msg, { longs: String, enums: String, bytes: Array, defaults: false, json: true }));
      }
    } catch (e) {
      if (ch.decodeErrors++ === 0) {
        this.problems.push(`channel ${ch.channel.id} (${ch.channel.topic}): decode failed: ${e.message}`);
      }
    }
  }

  // The writer's own Statistics record is a cheap cross-check on what we counted.
  #checkStatistics() {
    const st = this.statistics;
    if (!st) return;
    if (st.messageCount !== BigInt(this.messageCount))
      this.problems.push(`Statistics.messageCount ${st.messageCount} != ${this.messageCount} messages read`);
    for (const [id, n] of st.channelMessageCounts) {
      const seen = this.channels.get(id)?.count ?? 0;
      if (n !== BigInt(seen)) this.problems.push(`Statistics count for channel ${id} is ${n}, read ${seen}`);
    }
  }

  toJSON(indexed) {
    this.#checkStatistics();
    const channels = [...this.channels.values()]
      .sort((a, b) => a.channel.id - b.channel.id)
      .map(({ channel: c, count, first, last, decoded, decodeErrors, sample }) => {
        const schema = this.schemas.get(c.schemaId);
        const entry = {
          id: c.id, topic: c.topic, messageEncoding: c.messageEncoding,
          schemaName: schema?.name ?? "", schemaEncoding: schema?.encoding ?? "",
          count, firstLogTimeNs: first?.toString() ?? null, lastLogTimeNs: last?.toString() ?? null,
        };
        if (this.decode && schema?.encoding === "protobuf")
          Object.assign(entry, { decoded: decoded ?? 0, decodeErrors: decodeErrors ?? 0, sample: sample ?? null });
        return entry;
      });
    const { profile, library } = this.header;
    return { indexed, profile, library, messageCount: this.messageCount, channels,
      chunkCompression: [...this.compressions].sort(), problems: this.problems };
  }
}

async function readIndexed(fh, size, summary, decompressHandlers) {
  const readable = { size: async () => BigInt(size), read: async (o, n) => readExactly(fh, Number(o), Number(n)) };
  const reader = await McapIndexedReader.Initialize({ readable, decompressHandlers });
  // The indexed reader only finds messages through chunk indexes; an unchunked
  // file (or one whose summary lists no chunks) has a valid summary but its
  // messages must be streamed.
  if (reader.chunkIndexes.length === 0) return "stream";
  summary.header = reader.header;
  summary.statistics = reader.statistics;
  for (const s of reader.schemasById.values()) summary.addSchema(s);
  for (const c of reader.channelsById.values()) summary.addChannel(c);
  for (const ci of reader.chunkIndexes) summary.compressions.add(ci.compression);
  for await (const m of reader.readMessages({ validateCrcs: true })) summary.addMessage(m);
  return "done";
}

// Salvage path for files without a usable summary (writer killed, disk full):
// only complete records are parsed, so a cut-off chunk contributes nothing.
async function readStreaming(fh, size, summary, decompressHandlers) {
  const reader = new McapStreamReader({ includeChunks: true, decompressHandlers, validateCrcs: true });
  const handlers = {
    Header: (r) => { summary.header = r; },
    Schema: (r) => summary.addSchema(r),
    Channel: (r) => summary.addChannel(r),
    Message: (r) => summary.addMessage(r),
    Chunk: (r) => summary.compressions.add(r.compression),
    Statistics: (r) => { summary.statistics = r; },
  };
  try {
    for (let offset = 0; offset < size && !reader.done(); ) {
      const piece = await readExactly(fh, offset, Math.min(STREAM_PIECE, size - offset));
      offset += piece.length;
      reader.append(piece);
      for (let r; (r = reader.nextRecord()); ) handlers[r.type]?.(r);
    }
    if (!reader.done())
      summary.problems.push(`stream ended without Footer; ${reader.bytesRemaining()} trailing bytes not parsed`);
  } catch (e) {
    summary.problems.push(`streaming read stopped: ${e.message}`);
  }
}

async function main() {
  const args = process.argv.slice(2);
  const decode = args.includes("--decode");
  const files = args.filter((a) => a !== "--decode");
  if (files.length !== 1 || files[0].startsWith("--")) fail("usage: node mcap_summary.mjs FILE.mcap [--decode]");

  const fh = await open(files[0], "r").catch((e) => fail(`cannot open ${files[0]}: ${e.message}`));
  try {
    const { size } = await fh.stat();
    const magic = await readExactly(fh, 0, Math.min(8, size));
    if (!hasMcapPrefix(new DataView(magic.buffer))) fail(`${files[0]} is not an MCAP file (bad magic)`);

    // Loads the bz2/lz4/zstd wasm modules from node_modules (no network).
    const decompressHandlers = await loadDecompressHandlers();
    let summary = new Summary(decode);
    let outcome;
    try {
      outcome = await readIndexed(fh, size, summary, decompressHandlers);
    } catch (e) {
      outcome = `indexed read failed: ${e.message}`;
    }
    if (outcome !== "done") {
      // Start over: a half-finished indexed pass must not double-count.
      summary = new Summary(decode);
      if (outcome !== "stream") summary.problems.push(outcome);
      await readStreaming(fh, size, summary, decompressHandlers);
    }
    const indexed = outcome === "done" || outcome === "stream";
    if (!summary.header) fail(`${files[0]}: no complete Header record (${summary.problems.join("; ")})`);
    process.stdout.write(JSON.stringify(summary.toJSON(indexed), null, 2) + "\n");
  } finally {
    await fh.close();
  }
}

await main();
