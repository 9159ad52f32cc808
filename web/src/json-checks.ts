// Small checks for parsed JSON, shared by the client-message validator and the server-message
// decoder. Each message kind is described by a table of field rules (like its JSON Schema with
// "additionalProperties": false), so validating is one loop and the tables read like the schema.

export type JsonObject = Record<string, unknown>;

export function isJsonObject(value: unknown): value is JsonObject {
  return typeof value === 'object' && value !== null && !Array.isArray(value);
}

export function isString(value: unknown): value is string {
  return typeof value === 'string';
}

export function isBoolean(value: unknown): value is boolean {
  return typeof value === 'boolean';
}

/** A JSON number (JSON cannot carry NaN or infinities, but values built in code can). */
export function isFiniteNumber(value: unknown): value is number {
  return typeof value === 'number' && Number.isFinite(value);
}

/** JSON Schema's "integer": a number without a fractional part (so 800.0 counts, as in the schema). */
export function isInteger(value: unknown): value is number {
  return typeof value === 'number' && Number.isInteger(value);
}

export function isNumberIn(value: unknown, min: number, max: number): value is number {
  return isFiniteNumber(value) && value >= min && value <= max;
}

export function isIntegerIn(value: unknown, min: number, max: number): value is number {
  return isInteger(value) && value >= min && value <= max;
}

export function isOneOf<T>(value: unknown, options: readonly T[]): value is T {
  return options.includes(value as T);
}

/** JSON Schema's maxLength counts Unicode code points, not UTF-16 units. */
export function codePointLength(text: string): number {
  let count = 0;
  for (const _ of text) count++;
  return count;
}

export interface FieldRule {
  required: boolean;
  /** What the value must be, in words, for error messages. */
  expected: string;
  check: (value: unknown) => boolean;
}

export type FieldRules = Readonly<Record<string, FieldRule>>;

export function required(expected: string, check: (value: unknown) => boolean): FieldRule {
  return { required: true, expected, check };
}

export function optional(expected: string, check: (value: unknown) => boolean): FieldRule {
  return { required: false, expected, check };
}

/**
 * Checks an object against its field rules: every required field present, every present field
 * known and valid. Returns null when it passes, else what was wrong.
 */
export function checkFields(object: JsonObject, rules: FieldRules, context: string): string | null {
  for (const [name, rule] of Object.entries(rules)) {
    if (rule.required && !Object.hasOwn(object, name)) return `${context}: missing '${name}' (${rule.expected})`;
  }
  for (const [name, value] of Object.entries(object)) {
    const rule = rules[name];
    if (rule === undefined) return `${context}: unknown field '${name}'`;
    if (!rule.check(value)) return `${context}: '${name}' must be ${rule.expected}`;
  }
  return null;
}

/** Checks every item of an array with `checkItem` (null = fine); returns the first problem. */
export function checkItems(
  items: readonly unknown[],
  checkItem: (item: unknown, context: string) => string | null,
  context: string,
): string | null {
  for (let i = 0; i < items.length; i++) {
    const problem = checkItem(items[i], `${context}[${i}]`);
    if (problem !== null) return problem;
  }
  return null;
}
