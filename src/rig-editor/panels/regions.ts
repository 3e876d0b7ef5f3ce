/**
 * Panel 4 · Region: the selected anchor's region settings (radius in mm on the page, m in the state),
 * where its weights come from, and the heat-map choice.
 */
import type { RegionSettings } from '../../rig/params.js';
import type { EditorStore } from '../actions.js';
import type { HeatMode } from '../state.js';
import { watch } from '../store.js';
import { byId } from './dom.js';

/** Wires the region inputs and shows the selected region; returns the unsubscribe function. */
export function mountRegions(store: EditorStore): () => void {
  const inputs = {
    radius: byId<HTMLInputElement>('radius'),
    peak: byId<HTMLInputElement>('peak'),
    falloff: byId<HTMLInputElement>('falloff'),
    side: byId<HTMLSelectElement>('side'),
    avoidLids: byId<HTMLInputElement>('avoid-lids'),
  };
  const read = (): RegionSettings => ({
    radius: Number(inputs.radius.value) / 1000,
    peak: Number(inputs.peak.value),
    falloff: Number(inputs.falloff.value),
    side: inputs.side.value as RegionSettings['side'],
    avoidLids: inputs.avoidLids.checked,
  });
  for (const el of Object.values(inputs)) el.addEventListener('input', () => store.actions.setRegion(read()));
  const heat = byId<HTMLSelectElement>('heat');
  store.actions.setHeat(heat.value as HeatMode);
  heat.addEventListener('change', () => store.actions.setHeat(heat.value as HeatMode));

  const name = byId('region-name');
  const source = byId('region-source');
  const out = { radius: byId('radius-out'), peak: byId('peak-out'), falloff: byId('falloff-out') };
  return watch(
    store,
    (s) => [s.selected, s.regions, s.rigging, s.weightsVersion],
    ({ selected, regions, rigging }) => {
      const r = regions[selected];
      name.textContent = selected;
      inputs.radius.value = String(r.radius * 1000);
      inputs.peak.value = String(r.peak);
      inputs.falloff.value = String(r.falloff);
      inputs.side.value = r.side;
      inputs.avoidLids.checked = r.avoidLids;
      out.radius.textContent = `${(r.radius * 1000).toFixed(1)} mm`;
      out.peak.textContent = r.peak.toFixed(2);
      out.falloff.textContent = r.falloff.toFixed(2);
      source.textContent = rigging
        ? rigging.fromFile.has(selected)
          ? 'weights: kept from the file (edit a setting or move the anchor to recompute)'
          : `weights: computed, ${rigging.welded[selected].filter((w) => w > 0).length} vertices`
        : 'weights: place all 18 anchors first';
    },
  );
}
