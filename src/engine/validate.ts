import { EmofaceError } from './errors.js';

/** Formats a value for an error message (strings quoted, numbers as written). */
export function describeValue(value: unknown): string {
  if (typeof value === 'string') return JSON.stringify(value);
  if (typeof value === 'number') return String(value);
  if (value === undefined) return 'undefined';
  try {
    return JSON.stringify(value) ?? String(value);
  } catch {
    return String(value);
  }
}

/** Throws unless `value` is a finite number (not NaN, not ±Infinity). Returns it. */
export function requireFinite(field: string, value: unknown): number {
  if (typeof value !== 'number' || !Number.isFinite(value)) {
    throw new EmofaceError(field, value, `${field} must be a finite number, got ${describeValue(value)}`);
  }
  return value;
}

/** Throws unless `value` is a finite number ≥ 0. Returns it. */
export function requireNonNegative(field: string, value: unknown): number {
  if (typeof value !== 'number' || !Number.isFinite(value) || value < 0) {
    throw new EmofaceError(field, value, `${field} must be a finite number ≥ 0, got ${describeValue(value)}`);
  }
  return value;
}

/** Throws unless `value` is a finite number > 0. Returns it. */
export function requirePositive(field: string, value: unknown): number {
  if (typeof value !== 'number' || !Number.isFinite(value) || value <= 0) {
    throw new EmofaceError(field, value, `${field} must be a finite number > 0, got ${describeValue(value)}`);
  }
  return value;
}
