// Parses Mermaid diagrams with the real `mermaid` package under jsdom (no browser) and reports
// what Mermaid understood, so the Python tests can round-trip labels.
//
// Protocol: one JSON string (a diagram's text) per stdin line; for each, one JSON line on
// stdout: {"ok": true, "type": ..., "states": {id: [descriptions]}, "transitions":
// [[from, to, label]]} with Mermaid's entity codes decoded to characters, or
// {"ok": false, "error": message}. With a file argument, parses that file once instead.
import { readFileSync } from "node:fs";
import { createInterface } from "node:readline";
import { JSDOM } from "jsdom";

const dom = new JSDOM("<!DOCTYPE html><body></body>", { pretendToBeVisual: true });
globalThis.window = dom.window;
globalThis.document = dom.window.document;
const { default: mermaid } = await import("mermaid");
mermaid.initialize({ startOnLoad: false });

const scratch = dom.window.document.createElement("textarea");

// Mermaid swaps `#35;` / `#lt;` for placeholders before parsing and turns them into HTML
// entities when drawing; undo both steps the way a browser would.
function decode(text) {
  const html = text
    .replace(/ﬂ°°(\d+)¶ß/g, (_, code) => `&#${code};`)
    .replace(/ﬂ°(\w+)¶ß/g, (_, name) => `&${name};`);
  scratch.innerHTML = html;
  return scratch.value;
}

async function parse(text) {
  try {
    const diagram = await mermaid.mermaidAPI.getDiagramFromText(text);
    const db = diagram.db;
    const states = {};
    for (const [id, state] of db.getStates()) {
      states[id] = state.descriptions.map(decode);
    }
    const transitions = db.getRelations().map((r) => [r.id1, r.id2, decode(r.relationTitle ?? "")]);
    return { ok: true, type: diagram.type, states, transitions };
  } catch (error) {
    return { ok: false, error: String(error?.message ?? error) };
  }
}

if (process.argv[2]) {
  const result = await parse(readFileSync(process.argv[2], "utf8"));
  process.stdout.write(JSON.stringify(result) + "\n");
  process.exit(result.ok ? 0 : 1);
}
const lines = createInterface({ input: process.stdin });
for await (const line of lines) {
  process.stdout.write(JSON.stringify(await parse(JSON.parse(line))) + "\n");
}
