import { describe, expect, it } from 'vitest';
import { hashSeed } from '../../src/engine/index.js';
import { balancedLatinSquare, labelOrder, shuffle, trialOrder } from '../../src/study/order.js';

const LABELS = [
  'joy',
  'sad',
  'angry',
  'surprised',
  'disgusted',
  'afraid',
  'enthusiastic',
  'furious',
  'frustrated',
  'evil',
];
const CONDITIONS = [1, 2, 3, 4, 5, 6];

describe('label order', () => {
  it('is an exact, seeded shuffle per participant', () => {
    expect(hashSeed('P001')).toBe(2640576162);
    expect(labelOrder(LABELS, hashSeed('P001'))).toEqual([
      'afraid',
      'frustrated',
      'furious',
      'surprised',
      'sad',
      'evil',
      'angry',
      'joy',
      'disgusted',
      'enthusiastic',
    ]);
    expect(labelOrder(LABELS, hashSeed('P001'))).toEqual(labelOrder(LABELS, hashSeed('P001')));
    expect(labelOrder(LABELS, hashSeed('P002'))).not.toEqual(labelOrder(LABELS, hashSeed('P001')));
  });

  it('is a permutation; "fixed" keeps the protocol order', () => {
    expect([...labelOrder(LABELS, 5)].sort()).toEqual([...LABELS].sort());
    expect(labelOrder(LABELS, 5, 'fixed')).toEqual(LABELS);
  });

  it('every label is first about equally often over many participants', () => {
    const firsts = new Map<string, number>();
    for (let i = 0; i < 5000; i++) {
      const first = labelOrder(LABELS, hashSeed(`p${i}`))[0]!;
      firsts.set(first, (firsts.get(first) ?? 0) + 1);
    }
    for (const l of LABELS) expect(firsts.get(l)).toBeGreaterThan(400);
  });
});

describe('trial order', () => {
  it('random: an exact seeded order over all 60 condition × expression pairs, each once', () => {
    const { trials } = trialOrder(CONDITIONS, LABELS, 42);
    expect(trials.slice(0, 6)).toEqual([
      { conditionId: 5, expression: 'afraid' },
      { conditionId: 2, expression: 'enthusiastic' },
      { conditionId: 1, expression: 'angry' },
      { conditionId: 5, expression: 'joy' },
      { conditionId: 3, expression: 'evil' },
      { conditionId: 2, expression: 'angry' },
    ]);
    expect(trials).toHaveLength(60);
    expect(new Set(trials.map((t) => `${t.conditionId}/${t.expression}`)).size).toBe(60);
  });

  it('blocked-latin-square: blocks by condition in a Latin-square row, expressions shuffled within', () => {
    const o = trialOrder(CONDITIONS, LABELS, 42, 'blocked-latin-square');
    expect(o.squareRow).toBe(0);
    expect(o.blockOrder).toEqual([1, 2, 6, 3, 5, 4]);
    expect(o.trials.slice(0, 4)).toEqual([
      { conditionId: 1, expression: 'afraid' },
      { conditionId: 1, expression: 'disgusted' },
      { conditionId: 1, expression: 'sad' },
      { conditionId: 1, expression: 'enthusiastic' },
    ]);
    for (let b = 0; b < 6; b++) {
      const block = o.trials.slice(10 * b, 10 * b + 10);
      expect(new Set(block.map((t) => t.conditionId))).toEqual(new Set([o.blockOrder![b]]));
      expect(new Set(block.map((t) => t.expression)).size).toBe(10);
    }
    expect(trialOrder(CONDITIONS, LABELS, 43, 'blocked-latin-square').blockOrder).toEqual([2, 3, 1, 4, 6, 5]);
  });

  it('fixed: protocol order', () => {
    const { trials } = trialOrder([1, 2], ['joy', 'sad'], 1, 'fixed');
    expect(trials).toEqual([
      { conditionId: 1, expression: 'joy' },
      { conditionId: 1, expression: 'sad' },
      { conditionId: 2, expression: 'joy' },
      { conditionId: 2, expression: 'sad' },
    ]);
  });
});

describe('balanced Latin square', () => {
  const checkLatin = (sq: number[][], n: number) => {
    for (const row of sq) expect([...row].sort((a, b) => a - b)).toEqual([...Array(n).keys()]);
    for (let c = 0; c < n; c++) {
      const col = sq.slice(0, n).map((r) => r[c]);
      expect(new Set(col).size).toBe(n);
    }
  };
  const carryover = (sq: number[][]) => {
    const counts = new Map<string, number>();
    for (const row of sq)
      for (let i = 1; i < row.length; i++)
        counts.set(`${row[i - 1]}>${row[i]}`, (counts.get(`${row[i - 1]}>${row[i]}`) ?? 0) + 1);
    return counts;
  };

  it("n = 6 (the paper's conditions): each condition in each position once, each ordered pair adjacent once", () => {
    const sq = balancedLatinSquare(6);
    expect(sq).toHaveLength(6);
    checkLatin(sq, 6);
    const c = carryover(sq);
    expect(c.size).toBe(30);
    expect([...c.values()].every((v) => v === 1)).toBe(true);
  });

  it('n = 4 is the textbook Williams square', () => {
    expect(balancedLatinSquare(4)).toEqual([
      [0, 1, 3, 2],
      [1, 2, 0, 3],
      [2, 3, 1, 0],
      [3, 0, 2, 1],
    ]);
  });

  it('odd n uses 2n rows, balancing every ordered pair twice', () => {
    const sq = balancedLatinSquare(5);
    expect(sq).toHaveLength(10);
    checkLatin(sq, 5);
    const c = carryover(sq);
    expect(c.size).toBe(20);
    expect([...c.values()].every((v) => v === 2)).toBe(true);
  });

  it('rejects a bad size', () => {
    expect(() => balancedLatinSquare(0)).toThrow(/positive integer, got 0/);
  });

  it('shuffle does not modify its input', () => {
    const a = [1, 2, 3];
    shuffle(a, () => 0);
    expect(a).toEqual([1, 2, 3]);
  });
});
