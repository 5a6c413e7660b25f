// The "Equations" panel's formulas, typeset once at build time (run by `cargo xtask js`,
// xtask/src/math_prerender.rs): KaTeX turns each TeX source into MathML, which the browser
// draws itself; and the one font it is drawn with, STIX Two Math (a font with an OpenType MATH
// table, so that brackets and sums stretch), cut down to the glyphs these formulas use.
//
// Usage: node math.mjs IN.json OUT.json FONT.woff2
//   IN.json:    an array of TeX sources (display formulas).
//   OUT.json:   an object, each source -> its MathML (one <math display="block"> in a span).
//   FONT.woff2: the font, only the characters the MathML draws.
// The build fails, naming what, when KaTeX refuses a source, when MathML carries a `style`
// attribute (the page's Content-Security-Policy would block it), or when the cut font lacks
// a character the formulas draw.

import { readFileSync, writeFileSync } from "node:fs";
import { createRequire } from "node:module";

import subsetFont from "subset-font";
import fontverter from "fontverter";
import { Blob, Face } from "harfbuzzjs";

const require = createRequire(import.meta.url);
const katex = require("katex");
const FONT = require.resolve("@fontsource/stix-two-math/files/stix-two-math-latin-400-normal.woff2");

function die(message) {
  console.error(`math.mjs: ${message}`);
  process.exit(1);
}

const [input, output, fontOut] = process.argv.slice(2);
if (!input || !output || !fontOut) {
  console.error("usage: node math.mjs IN.json OUT.json FONT.woff2");
  process.exit(2);
}

const sources = JSON.parse(readFileSync(input, "utf8"));
const out = {};
let failed = false;
for (const tex of sources) {
  try {
    const mathml = katex.renderToString(tex, {
      displayMode: true,
      output: "mathml",
      throwOnError: true,
    });
    if (/\sstyle=/.test(mathml)) {
      throw new Error("its MathML has a style attribute, which the page's CSP blocks");
    }
    out[tex] = mathml;
  } catch (e) {
    console.error(`math.mjs: cannot typeset ${JSON.stringify(tex)}: ${e && e.message ? e.message : e}`);
    failed = true;
  }
}
if (failed) process.exit(1);

// What the browser draws: the MathML's text (not the TeX annotations), with each letter's
// mathematical italic form too (MathML Core draws a one-letter <mi> as U+1D434.. for A-Z,
// U+1D44E.. for a-z, with h at U+210E; Greek at U+1D6E2..), and the combining dots that
// accents may be drawn with.
const MATH_ITALIC = {
  "h": 0x210e,
  "\u03d5": 0x1d719, // phi symbol
  "\u03d1": 0x1d717, // theta symbol
  "\u03f5": 0x1d716, // lunate epsilon
  "\u2202": 0x1d715, // partial
};
function italic(c) {
  const x = c.codePointAt(0);
  if (MATH_ITALIC[c]) return String.fromCodePoint(MATH_ITALIC[c]);
  if (x >= 0x61 && x <= 0x7a) return String.fromCodePoint(0x1d44e + x - 0x61);
  if (x >= 0x41 && x <= 0x5a) return String.fromCodePoint(0x1d434 + x - 0x41);
  if (x >= 0x3b1 && x <= 0x3c9) return String.fromCodePoint(0x1d6fc + x - 0x3b1);
  if (x >= 0x391 && x <= 0x3a9) return String.fromCodePoint(0x1d6e2 + x - 0x391);
  return "";
}
let drawn = "";
for (const mathml of Object.values(out)) {
  drawn += mathml
    .replace(/<annotation[^]*?<\/annotation>/g, "")
    .replace(/<[^>]+>/g, "")
    .replace(/&amp;/g, "&").replace(/&lt;/g, "<").replace(/&gt;/g, ">");
}
const chars = new Set([...drawn].filter((c) => c.trim() !== ""));
for (const c of [...chars]) {
  const i = italic(c);
  if (i) chars.add(i);
}
chars.add("\u0307");
chars.add("\u0308");
const text = [...chars].join("");

// Name ids 13 and 14 (the licence and its address) kept beside the default 0-6 (copyright,
// names): the OFL asks that every copy carry its licence.
const font = await subsetFont(readFileSync(FONT), text, {
  targetFormat: "woff2",
  preserveNameIds: [0, 1, 2, 3, 4, 5, 6, 13, 14],
});
const face = new Face(new Blob(await fontverter.convert(font, "sfnt")));
const covered = new Set(face.collectUnicodes());
const missing = [...chars].filter((c) => !covered.has(c.codePointAt(0)));
if (missing.length) {
  die(`the font lacks ${missing.map((c) => "U+" + c.codePointAt(0).toString(16).toUpperCase().padStart(4, "0")).join(", ")}`);
}
writeFileSync(output, JSON.stringify(out));
writeFileSync(fontOut, font);
console.error(`math.mjs: ${Object.keys(out).length} formulas; font: ${chars.size} characters, ${font.length} bytes`);
