/**
 * The one error class the engine throws for bad input.
 *
 * Every message names the offending value and what is allowed, e.g.
 * `intensity must be a finite number ≥ 0, got -1`.
 */
export class EmofaceError extends Error {
  /** Which argument or field was bad, e.g. `"intensity"` or `"expression"`. */
  readonly field: string;
  /** The value that was rejected, as given. */
  readonly value: unknown;

  constructor(field: string, value: unknown, message: string) {
    super(message);
    this.name = 'EmofaceError';
    this.field = field;
    this.value = value;
  }
}
