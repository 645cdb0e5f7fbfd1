// Tests the TextMate grammar with the engine VS Code uses (vscode-textmate
// over the Oniguruma regex library): every shipped `.fab` file (domains/ and
// stdlib/) tokenises and ends back at the grammar's top level (no rule left
// open), and chosen tokens of domains/tube_pull get their scopes.
//
// Run: `npm test` (or `node test/grammar.test.js`) after `npm install`.
'use strict';

const fs = require('fs');
const path = require('path');
const assert = require('assert');

const here = path.join(__dirname, '..');
const root = path.join(here, '..', '..');
const grammarPath = path.join(here, 'syntaxes', 'faber.tmLanguage.json');

let vsctm;
let oniguruma;
try {
  vsctm = require('vscode-textmate');
  oniguruma = require('vscode-oniguruma');
} catch (e) {
  console.error('grammar test: vscode-textmate / vscode-oniguruma are not installed (run `npm install` in editors/vscode)');
  process.exit(1);
}

/** Every `.fab` file under `dir`, sorted; hidden folders and target/ skipped. */
function fabFiles(dir) {
  const out = [];
  for (const e of fs.readdirSync(dir, { withFileTypes: true })) {
    if (e.name.startsWith('.') || e.name === 'target' || e.name === 'node_modules') continue;
    const p = path.join(dir, e.name);
    if (e.isDirectory()) out.push(...fabFiles(p));
    else if (e.name.endsWith('.fab')) out.push(p);
  }
  return out.sort();
}

async function loadGrammar() {
  const wasm = fs.readFileSync(require.resolve('vscode-oniguruma/release/onig.wasm'));
  await oniguruma.loadWASM(wasm.buffer.slice(wasm.byteOffset, wasm.byteOffset + wasm.byteLength));
  const registry = new vsctm.Registry({
    onigLib: Promise.resolve({
      createOnigScanner: (sources) => new oniguruma.OnigScanner(sources),
      createOnigString: (s) => new oniguruma.OnigString(s),
    }),
    loadGrammar: async (scopeName) => {
      if (scopeName !== 'source.faber') return null;
      const text = fs.readFileSync(grammarPath, 'utf8');
      return vsctm.parseRawGrammar(text, grammarPath);
    },
  });
  return registry.loadGrammar('source.faber');
}

/** Tokenises a text: one array of `{ text, scopes }` per line, and the final rule stack. */
function tokenise(grammar, text) {
  let stack = vsctm.INITIAL;
  const lines = [];
  for (const line of text.split('\n')) {
    const r = grammar.tokenizeLine(line, stack);
    lines.push(
      r.tokens.map((t) => ({ text: line.slice(t.startIndex, t.endIndex), start: t.startIndex, scopes: t.scopes }))
    );
    stack = r.ruleStack;
  }
  return { lines, stack };
}

let failures = 0;
let checks = 0;

/** Asserts that a token of `line` (1-based) spelling `word` (the nth such, 1-based) has a scope starting with `scope`. */
function expectScope(file, lines, lineNo, word, scope, nth = 1) {
  checks++;
  const tokens = lines[lineNo - 1] || [];
  const matching = tokens.filter((t) => t.text === word);
  const tok = matching[nth - 1];
  const where = `${file}:${lineNo} \`${word}\``;
  if (!tok) {
    failures++;
    console.error(`FAIL ${where}: no such token; tokens: ${tokens.map((t) => JSON.stringify(t.text)).join(' ')}`);
    return;
  }
  if (!tok.scopes.some((s) => s === scope || s.startsWith(scope + '.'))) {
    failures++;
    console.error(`FAIL ${where}: expected ${scope}, got ${tok.scopes.join(' ')}`);
  }
}

/** Asserts that no token of the line has a scope starting with `scope`. */
function expectNoScope(file, lines, lineNo, word, scope) {
  checks++;
  const tokens = (lines[lineNo - 1] || []).filter((t) => t.text === word);
  if (tokens.length === 0 || tokens.some((t) => t.scopes.some((s) => s.startsWith(scope)))) {
    failures++;
    console.error(`FAIL ${file}:${lineNo} \`${word}\`: must exist and not be ${scope}`);
  }
}

/** The 1-based number of the first line of `text` that contains `needle`. */
function lineOf(text, needle) {
  const i = text.split('\n').findIndex((l) => l.includes(needle));
  assert.ok(i >= 0, `no line contains ${needle}`);
  return i + 1;
}

async function main() {
  const grammar = await loadGrammar();
  assert.ok(grammar, 'the grammar loads');

  // Every shipped file tokenises and closes every rule it opens.
  const files = [...fabFiles(path.join(root, 'domains')), ...fabFiles(path.join(root, 'stdlib'))];
  assert.ok(files.length >= 5, `found only ${files.length} .fab files`);
  for (const f of files) {
    const text = fs.readFileSync(f, 'utf8');
    const { stack } = tokenise(grammar, text);
    checks++;
    if (stack.depth !== 1) {
      failures++;
      console.error(`FAIL ${path.relative(root, f)}: a rule is still open at the end of the file (stack depth ${stack.depth})`);
    }
  }

  // Chosen tokens of the paper's domain.
  const rel = 'domains/tube_pull/tube_pull.fab';
  const text = fs.readFileSync(path.join(root, rel), 'utf8');
  const { lines } = tokenise(grammar, text);
  const at = (needle) => lineOf(text, needle);
  const e = (needle, word, scope, nth) => expectScope(rel, lines, at(needle), word, scope, nth);

  e('% The paper', '%', 'comment.line.percentage.faber');
  e('% The paper', " The paper's domain: pull a cube out of a tube with a hook.", 'comment.line.percentage.faber');
  e('module tube_pull;', 'module', 'storage.type.module');
  e('module tube_pull;', 'tube_pull', 'entity.name.namespace');
  e('use std::geometry;', 'use', 'keyword.control.import');
  e('use std::geometry;', 'std', 'entity.name.namespace');
  e('use std::geometry;', 'geometry', 'entity.name.namespace');
  e('sort cube <: object;', 'sort', 'storage.type.sort');
  e('sort cube <: object;', 'cube', 'entity.name.type.sort');
  e('sort cube <: object;', '<:', 'keyword.operator.subsort');
  e('sort cube <: object;', 'object', 'entity.name.type.sort');
  e('object bench: table;', 'object', 'storage.type.object');
  e('object bench: table;', 'bench', 'variable.other.constant.object');
  e('object bench: table;', 'table', 'entity.name.type.sort');
  e('sort cube_place =', 'left_back', 'variable.other.enummember');
  e('tool right_hook(reach', 'tool', 'storage.type.tool');
  e('tool right_hook(reach', 'right_hook', 'entity.name.type.tool');
  e('tool right_hook(reach', 'reach', 'variable.parameter');
  e('tool right_hook(reach', 'number', 'entity.name.type.sort');
  e('part hook: bar(reach', 'part', 'storage.type.part');
  e('part hook: bar(reach', 'hook', 'variable.other.property.part');
  e('part hook: bar(reach', 'bar', 'support.function.shape');
  e('part hook: bar(reach', '0.02', 'constant.numeric');
  e('part hook: bar(reach', 'attached', 'keyword.other');
  e('part hook: bar(reach', 'handle', 'variable.other.property.part');
  e('tool hook_w1 = right_hook', 'hook_w1', 'variable.other.constant.object');
  e('tool hook_w1 = right_hook', 'right_hook', 'entity.name.type.tool');
  e('scene tube_world {', 'scene', 'storage.type.scene');
  e('scene tube_world {', 'tube_world', 'entity.name.type.world');
  e('robot "../robots', 'robot', 'keyword.other');
  e('robot "../robots', '../robots/baxter_left_arm.urdf', 'string.quoted.double');
  e('camera overhead', 'overhead', 'variable.other.constant.object');
  e('camera overhead', 'gaussian', 'support.function');
  e('camera overhead', 'resolution', 'variable.other.property');
  e('bench at (0.0, 0.5', 'bench', 'variable.other.constant.object');
  e('bench at (0.0, 0.5', 'size', 'variable.other.property');
  e('derived place_centre(p', 'derived', 'storage.type.predicate.derived');
  e('derived place_centre(p', 'place_centre', 'entity.name.function.predicate');
  e('derived place_centre(p', 'cube_place', 'entity.name.type.sort');
  e('place_centre(left_back, -0.05', 'place_centre', 'entity.name.function');
  e('place_centre(left_back, -0.05', '.', 'punctuation.terminator.clause');
  e('fluent tool_pose(h: part', 'fluent', 'storage.type.predicate.fluent');
  e('fluent tool_pose(h: part', 'tool_pose', 'entity.name.function.predicate');
  e('behaviour place_tool(t', 'behaviour', 'storage.type.behaviour');
  e('behaviour place_tool(t', 'place_tool', 'entity.name.function.behaviour');
  e('action position_tool(t', 'action', 'storage.type.action');
  e('action position_tool(t', 'position_tool', 'entity.name.function.action');
  e('action position_tool(t', 'cube', 'entity.name.type.sort');
  e('pre: in_gripper(t), gripping', 'pre', 'keyword.other.field');
  e('pre: in_gripper(t), gripping', 'in_gripper', 'entity.name.function');
  e('does: place_tool(t, solve', 'solve', 'keyword.other.solve');
  e('hook_n3_handle: (0.005', 'hook_n3_handle', 'variable.other.constant.object');
  e('state teacher_placed {', 'state', 'storage.type.state');
  // In a demo, `action a(x);` is a step: its arguments are objects, not sorts.
  expectNoScope(rel, lines, at('action position_tool(hook_n3'), 'hook_n3', 'entity.name.type');
  e('action position_tool(hook_n3', 'position_tool', 'entity.name.function');
  e('    trials 30;', 'trials', 'variable.other.property.setting');
  e('learn tool_pose from teacher', 'learn', 'storage.type.learn');
  e('learn tool_pose from teacher', 'from', 'keyword.other');
  e('problem cube_out {', 'problem', 'storage.type.problem');
  e('goal: out_of_tube(cube, tube)', 'goal', 'keyword.other.field');

  // Variables, clauses and a match body in the stdlib and the hypotheses.
  const hrel = 'domains/tube_pull/expected/final.fab';
  const htext = fs.readFileSync(path.join(root, hrel), 'utf8');
  const h = tokenise(grammar, htext).lines;
  const hl = lineOf(htext, 'hg: tool_pose(Handle, Box) :-');
  expectScope(hrel, h, hl, 'hg', 'keyword.other.field');
  expectScope(hrel, h, hl, 'Handle', 'variable.other');
  expectScope(hrel, h, hl, ':-', 'keyword.operator.neck');
  expectScope(hrel, h, hl, 'attached_side', 'entity.name.function');
  expectScope(hrel, h, lineOf(htext, 'example 1 positive'), 'example', 'keyword.other');
  expectScope(hrel, h, lineOf(htext, 'use "../tube_pull.fab";'), '../tube_pull.fab', 'string.quoted.double');

  const grel = 'stdlib/geometry.fab';
  const gtext = fs.readFileSync(path.join(root, grel), 'utf8');
  const g = tokenise(grammar, gtext).lines;
  const gl = lineOf(gtext, 'spatial touching(a: object');
  expectScope(grel, g, gl, 'spatial', 'storage.type.predicate.spatial');
  expectScope(grel, g, gl, 'tolerance', 'keyword.other');
  expectScope(grel, g, gl, '0.01', 'constant.numeric');
  expectScope(grel, g, lineOf(gtext, 'match s {'), 'match', 'keyword.other');
  const ml = lineOf(gtext, 'left => a.xmin ~= b.xmax');
  expectScope(grel, g, ml, '=>', 'keyword.operator.arrow');
  expectScope(grel, g, ml, '~=', 'keyword.operator.comparison');
  expectScope(grel, g, ml, 'xmin', 'variable.other.property');
  expectScope(grel, g, lineOf(gtext, 'sort side <: face'), 'right', 'variable.other.enummember');

  // Small cases: block comments, quoted atoms, numbers, negation.
  const srel = '<inline>';
  const stext = [
    '/* a block',
    '   comment */ p(X) :- \\+ q(X, \'it\'\'s\', 0x1F, 1.5e3), X \\= 2.',
    '% not(X) is a call, not the keyword',
    'r :- not(s), t(_).',
  ].join('\n');
  const s = tokenise(grammar, stext).lines;
  expectScope(srel, s, 1, '/*', 'comment.block');
  expectScope(srel, s, 2, '   comment ', 'comment.block');
  expectScope(srel, s, 2, 'p', 'entity.name.function');
  expectScope(srel, s, 2, '\\+', 'keyword.operator.negation');
  expectScope(srel, s, 2, "''", 'constant.character.escape');
  expectScope(srel, s, 2, '0x1F', 'constant.numeric.hex');
  expectScope(srel, s, 2, '1.5e3', 'constant.numeric');
  expectScope(srel, s, 2, '\\=', 'keyword.operator.comparison');
  expectScope(srel, s, 4, 'not', 'entity.name.function');
  expectNoScope(srel, s, 4, 'not', 'keyword');
  expectScope(srel, s, 4, '_', 'variable.language.anonymous');

  if (failures > 0) {
    console.error(`grammar test: ${failures} of ${checks} checks failed`);
    process.exit(1);
  }
  console.log(`grammar test: ${checks} checks passed (${files.length} shipped .fab files tokenised)`);
}

main().catch((err) => {
  console.error(err);
  process.exit(1);
});
