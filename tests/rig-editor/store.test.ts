/**
 * The rig editor's store driven as a user drives the page, in node (no DOM, no three.js): open an
 * unrigged head, auto-place, move an anchor by a click, edit its region, export; a rig JSON chosen
 * before its head; the guided clicks; a rescale; errors in the status line.
 */
import { readFileSync } from 'node:fs';
import { NodeIO, type Document } from '@gltf-transform/core';
import { ALL_EXTENSIONS } from '@gltf-transform/extensions';
import Ajv2020 from 'ajv/dist/2020.js';
import { describe, expect, it } from 'vitest';
import { FEATURES } from '../../src/engine/index.js';
import { createEditorStore, SHOW_INTENSITY } from '../../src/rig-editor/actions.js';
import { expressionMix, heatWeights, posedPositions } from '../../src/rig-editor/pose.js';
import { baseName, placementOrder, rigJson, riggedDocument } from '../../src/rig-editor/state.js';
import { createStore, watch } from '../../src/rig-editor/store.js';
import { importRig } from '../../src/rig/format.js';
import { scaling } from '../../src/rig/affine.js';

const io = new NodeIO().registerExtensions(ALL_EXTENSIONS);
const bytes = (name: string) => new Uint8Array(readFileSync(`public/heads/${name}.glb`));
const rigOf = (name: string) =>
  importRig(JSON.parse(readFileSync(`public/heads/${name}.rig.json`, 'utf8')) as unknown);

/** The bundled male head with its morph targets and emoface extras stripped: an unrigged head. */
async function plainHead(): Promise<Document> {
  const doc = await io.readBinary(bytes('male'));
  for (const m of doc.getRoot().listMeshes()) {
    for (const p of m.listPrimitives()) for (const t of p.listTargets()) p.removeTarget(t);
    m.setExtras({});
  }
  for (const n of doc.getRoot().listNodes()) n.setExtras({});
  return doc;
}

const dist = (a: ArrayLike<number>, b: ArrayLike<number>) =>
  Math.hypot(...Array.from(a, (x, k) => x - b[k]!));

describe('createStore / watch', () => {
  it('replaces the state, notifies with the previous one, and unsubscribes', () => {
    const store = createStore({ a: 1, b: 'x' });
    const seen: [number, number][] = [];
    const off = store.subscribe((s, prev) => seen.push([s.a, prev.a]));
    const before = store.getState();
    store.setState({ a: 2 });
    store.setState((s) => ({ a: s.a + 1 }));
    off();
    store.setState({ a: 9 });
    expect(seen).toEqual([
      [2, 1],
      [3, 2],
    ]);
    expect(before).toEqual({ a: 1, b: 'x' }); // not mutated
    expect(store.getState()).toEqual({ a: 9, b: 'x' });
  });

  it('runs a watcher now and when its selection changes, not otherwise', () => {
    const store = createStore({ a: 1, b: 'x' });
    const runs: number[] = [];
    watch(
      store,
      (s) => [s.a],
      (s) => runs.push(s.a),
    );
    store.setState({ b: 'y' });
    store.setState({ a: 1 });
    store.setState({ a: 2 });
    expect(runs).toEqual([1, 2]);
  });
});

describe('rig editor store, driven like the page', () => {
  it('load → auto-place → move an anchor → change its region → preview → export', async () => {
    const editor = createEditorStore();
    const { actions } = editor;
    const s0 = editor.getState();
    expect([s0.head, s0.rigging, s0.status, s0.selected, s0.mirror]).toEqual([
      null,
      null,
      null,
      'Nostrils',
      true,
    ]);

    const doc = await plainHead();
    const statuses: string[] = [];
    editor.subscribe((s, prev) => {
      if (s.status !== prev.status) statuses.push(s.status!.message);
    });
    await actions.openHead('plainhead.glb', async () => doc);
    let s = editor.getState();
    expect(statuses[0]).toBe('reading plainhead.glb…');
    expect(s.status!.message).toMatch(/^plainhead\.glb: 4 primitive\(s\), \d+ vertices\. Check scale/);
    expect(s.head!.source.primitives.every((p) => p.fileWeights === null)).toBe(true);
    expect(s.rigging).toBeNull();
    expect(s.head!.midlineX).toBeCloseTo(0, 2);

    actions.autoPlace();
    s = editor.getState();
    expect(Object.keys(s.anchors)).toHaveLength(18);
    expect(s.rigging!.fromFile.size).toBe(0);
    expect(s.status!.message).toMatch(/^anchors placed automatically \(template scale \d\.\d\d\)/);
    const auto = s.anchors;
    const version = s.weightsVersion;

    // Select the left cheek, "click" 1 cm to its right: it snaps to the surface, its mirror follows.
    actions.select('CheekLeft');
    expect(editor.getState().status!.message).toMatch(/^CheekLeft: .*Click on the head to move it\.$/);
    const cheek = auto.CheekLeft!;
    actions.place([cheek[0] + 0.01, cheek[1], cheek[2]]);
    s = editor.getState();
    expect(s.status!.message).toBe('CheekLeft moved.');
    expect(dist(s.anchors.CheekLeft!, cheek)).toBeGreaterThan(0.003);
    expect(s.anchors.CheekRight![0]).toBeCloseTo(2 * s.head!.midlineX - s.anchors.CheekLeft![0], 3);
    expect(s.anchors.Jaw).toBe(auto.Jaw);
    expect(s.rigging!.anchors.CheekLeft).toEqual(s.anchors.CheekLeft);
    expect(s.weightsVersion).toBe(version + 1);

    // A wider region for the cheek applies to both cheeks and recomputes their weights.
    const before = s.rigging!.welded.CheekLeft.filter((w) => w > 0).length;
    const wider = { ...s.regions.CheekLeft, radius: s.regions.CheekLeft.radius * 1.5 };
    actions.setRegion(wider);
    s = editor.getState();
    expect(s.regions.CheekLeft).toEqual(wider);
    expect(s.regions.CheekRight).toEqual(wider);
    expect(s.rigging!.regions.CheekRight).toEqual(wider);
    expect(s.rigging!.welded.CheekLeft.filter((w) => w > 0).length).toBeGreaterThan(before);

    // The region form has no midline-fade field: editing an inner brow keeps its fade.
    actions.select('BrowInnerLeft');
    const fade = editor.getState().regions.BrowInnerLeft.midlineFade;
    expect(fade).toBeGreaterThan(0);
    const { radius, peak, falloff, side, avoidLids } = editor.getState().regions.BrowInnerLeft;
    actions.setRegion({ radius: radius * 1.1, peak, falloff, side, avoidLids });
    expect(editor.getState().regions.BrowInnerLeft.midlineFade).toBe(fade);
    expect(editor.getState().regions.BrowInnerRight.midlineFade).toBe(fade);
    expect(editor.getState().regions.BrowInnerLeft.radius).toBeCloseTo(radius * 1.1, 12);
    actions.select('CheekLeft');

    // The preview: joy alone at 2.4 moves the face; the heat map shows the selected region.
    actions.showOnly('joy');
    s = editor.getState();
    expect(s.intensities['joy']).toBe(SHOW_INTENSITY);
    expect(Object.values(s.intensities).filter((k) => k !== 0)).toHaveLength(1);
    const source = s.head!.source;
    const posed = posedPositions(source, s.rigging, expressionMix(s.intensities), 0, null);
    expect(dist(posed[0]!, source.primitives[0]!.positions)).toBeGreaterThan(0.001);
    const heat = heatWeights(source, s.rigging, 'selected', s.selected);
    expect(heat[0]).toBe(s.rigging!.perPrimitive[0]![FEATURES.indexOf('CheekLeft')]);
    expect(heatWeights(source, s.rigging, 'off', s.selected)).toEqual([null, null, null, null]);

    // Export: the names, a rig JSON valid under its schema, and the rigged document.
    expect(baseName(s)).toBe('plainhead');
    const json = rigJson(s);
    expect([json.head, json.glb]).toEqual(['plainhead', 'plainhead-rigged.glb']);
    const validate = new Ajv2020({ allErrors: true, strict: true }).compile(
      JSON.parse(readFileSync('schemas/rig.schema.json', 'utf8')) as object,
    );
    expect(validate(json), JSON.stringify(validate.errors)).toBe(true);
    const back = importRig(JSON.parse(JSON.stringify(json)));
    expect(back.regions.CheekRight).toEqual(wider);
    const out = await riggedDocument(s);
    const face = out
      .getRoot()
      .listNodes()
      .find((n) => n.getName() === 'Face')!;
    expect((face.getMesh()!.getExtras() as { targetNames: string[] }).targetNames).toContain('joy');
  }, 120_000);

  it('places all 18 anchors with the 10 guided clicks (the right side mirrored)', async () => {
    const editor = createEditorStore();
    const { actions } = editor;
    await actions.openHead('plainhead.glb', plainHead);
    actions.autoPlace();
    const auto = editor.getState().anchors;
    const order = placementOrder(editor.getState());
    expect(order).toHaveLength(10);
    actions.startGuided();
    expect(editor.getState().status!.message).toMatch(new RegExp(`^Click: ${order[0]} — `));
    for (const f of order) actions.place(auto[f]!);
    const s = editor.getState();
    expect(s.guided).toBeNull();
    expect(s.status!.message).toMatch(/^all 18 anchors placed/);
    for (const f of FEATURES) expect(dist(s.anchors[f]!, auto[f]!), f).toBeLessThan(0.003);
  }, 120_000);

  it('applies a rig JSON chosen before its head, and keeps its regions from the file', async () => {
    const editor = createEditorStore();
    editor.actions.openRig(rigOf('female'));
    expect(editor.getState().status!.message).toBe('rig JSON read; now load its head.');
    expect(editor.getState().pendingRig).not.toBeNull();
    await editor.actions.openHead('female.glb', () => io.readBinary(bytes('female')));
    const s = editor.getState();
    expect(s.pendingRig).toBeNull();
    expect(s.rigging!.fromFile.size).toBe(18);
    expect(s.status!.message).toBe(
      'rig imported (bundled format): 18 region(s) kept from the glb, the rest computed.',
    );
  }, 60_000);

  it('rescales the head with its anchors, keeping the weights computed', async () => {
    const editor = createEditorStore();
    await editor.actions.openHead('plainhead.glb', plainHead);
    editor.actions.autoPlace();
    const before = editor.getState();
    editor.actions.transformBy(scaling(2));
    const s = editor.getState();
    expect(s.head!.source).not.toBe(before.head!.source);
    expect(s.head!.transform[0]).toBeCloseTo(2, 9);
    expect(s.anchors.Jaw![1]).toBeCloseTo(2 * before.anchors.Jaw![1], 2);
    expect(s.rigging).not.toBe(before.rigging);
    expect(s.rigging!.fromFile.size).toBe(0);
  }, 120_000);

  it('says what went wrong, as a warning', () => {
    const editor = createEditorStore();
    expect(() => editor.actions.autoPlace()).toThrow(/no head loaded/);
    editor.actions.fail(new Error('bad file'));
    expect(editor.getState().status).toEqual({ message: 'bad file', warn: true });
    editor.actions.place([0, 0, 0]); // no head: a click does nothing
    expect(editor.getState().anchors).toEqual({});
    expect(() => rigJson(editor.getState())).toThrow(/nothing to export/);
  });
});
