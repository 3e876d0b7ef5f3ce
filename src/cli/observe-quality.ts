/**
 * The paper's recognition coefficient (Broekens, Qu & Brinkman, Table 4): "As a measure for quality
 * (recognition accuracy) we propose to look at target_intensity/(average_intensity*nr_of_emotions)" —
 * the share of all perceived intensity of an expression that went to its target. Pure.
 */

/**
 * The recognition coefficient of one expression: `target / (average × number of labels)`, where
 * `average` is the mean perceived intensity over all labels and `target` the intensity of the target
 * label; for a target read as several labels (a blend read as its components) `target` is their sum.
 * @param intensities the mean perceived intensity of each label (any non-negative scale; for the
 *   paper's ratings 0–1, for the observer probabilities summing to 1, where the coefficient equals the
 *   target share)
 * @param targets indices into `intensities` of the target label(s); at least one, no repeats
 * @returns the coefficient, 0–1 (1: all perceived intensity on the target)
 * @throws RangeError for no labels, a negative or non-finite intensity, a bad target index, or all
 *   intensities 0 (undefined coefficient)
 */
export function recognitionCoefficient(intensities: readonly number[], targets: readonly number[]): number {
  const n = intensities.length;
  if (n === 0) throw new RangeError('recognitionCoefficient: no labels (intensities is empty)');
  for (const [i, x] of intensities.entries())
    if (!Number.isFinite(x) || x < 0)
      throw new RangeError(`recognitionCoefficient: intensities[${i}] is ${x}; allowed: finite numbers ≥ 0`);
  if (targets.length === 0) throw new RangeError('recognitionCoefficient: no target label');
  if (new Set(targets).size !== targets.length)
    throw new RangeError(`recognitionCoefficient: repeated target in [${targets.join(', ')}]`);
  for (const t of targets)
    if (!Number.isInteger(t) || t < 0 || t >= n)
      throw new RangeError(`recognitionCoefficient: target index ${t}; allowed: integers 0–${n - 1}`);
  const average = intensities.reduce((s, x) => s + x, 0) / n;
  if (average === 0) throw new RangeError('recognitionCoefficient: all intensities are 0');
  const target = targets.reduce((s, t) => s + intensities[t]!, 0);
  return target / (average * n);
}
