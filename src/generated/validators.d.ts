// Types of the generated ajv standalone validators (scripts/gen-validators.ts).
export interface SchemaError {
  instancePath: string;
  schemaPath: string;
  keyword: string;
  params: Record<string, unknown>;
  message?: string;
}
export interface Validator {
  (data: unknown): boolean;
  errors?: SchemaError[] | null;
}
export const validateProtocol: Validator;
export const validateResults: Validator;
export const validateTrial: Validator;
export const validateExport: Validator;
