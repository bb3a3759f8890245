$schema: "https://json-schema.org/draft/2020-12/schema"
description: >
  A study of the corrugation pipeline (docs/pipeline.md). Checked by
  snakemake.utils.validate (which fills the defaults below), then by
  corrugation.study.config.check_config (names, ranges, simulator limits, budget).
type: object
additionalProperties: false
required: [study, base, outputs, designs]

$defs:
  input_name:
    description: Scenario fields for model vehicle_track, x1..x3 for model ishigami.
    enum: [depth_mm, wavelength_m, axle_load_t, speed_kmh, x1, x2, x3]
  factor_name:
    description: >
      An input, or a model parameter written group.field as in fixed.params
      (e.g. supports.stiffness_n_per_m); check_config checks that the field exists.
    anyOf:
      - {$ref: "#/$defs/input_name"}
      - {type: string, pattern: "^[a-z][a-z0-9_]*[.][a-z][a-z0-9_]*$"}
  range:
    type: object
    additionalProperties: false
    required: [min, max]
    properties:
      min: {type: number}
      max: {type: number}
      distribution:
        enum: [uniform, loguniform]
        default: uniform
  values:
    type: array
    items: {type: [number, string]}
    minItems: 1
  seed:
    type: integer
    minimum: 0
    maximum: 4294967295

properties:
  study:
    description: "results go to results/<study>/"
    type: string
    pattern: "^[A-Za-z0-9][A-Za-z0-9_.-]*$"
  model:
    enum: [vehicle_track, ishigami]
    default: vehicle_track
  fixed:
    description: settings every run of the study shares
    type: object
    additionalProperties: false
    default: {}
    properties:
      discretisation:
        enum: [converged, paper]
        default: converged
      contact:
        enum: [linear, hertz]
        default: hertz
      params:
        description: "MODEL.md overrides, {group: {field: value}}"
        type: object
        default: {}
        additionalProperties: false
        properties:
          rail: {type: object}
          supports: {type: object}
          vehicle: {type: object}
          contact: {type: object}
  parameters:
    description: the ranges Sobol' and Morris sample, name -> range
    type: object
    default: {}
    propertyNames: {$ref: "#/$defs/factor_name"}
    additionalProperties: {$ref: "#/$defs/range"}
  base:
    description: the value of every input where a design does not vary it
    type: object
    propertyNames: {$ref: "#/$defs/factor_name"}
    additionalProperties: {type: [number, string]}
  outputs:
    description: the metrics the analysis reports
    type: array
    items: {type: string}
    minItems: 1
    uniqueItems: true
  designs:
    type: object
    additionalProperties: false
    minProperties: 1
    properties:
      oat:
        type: object
        additionalProperties: false
        required: [levels]
        properties:
          levels:
            type: object
            minProperties: 1
            propertyNames: {$ref: "#/$defs/factor_name"}
            additionalProperties: {$ref: "#/$defs/values"}
      grid:
        type: object
        additionalProperties: false
        required: [factors]
        properties:
          factors:
            type: object
            minProperties: 1
            propertyNames: {$ref: "#/$defs/factor_name"}
            additionalProperties: {$ref: "#/$defs/values"}
      sobol:
        type: object
        additionalProperties: false
        required: [n]
        properties:
          n: {type: integer, minimum: 1}
          second_order: {type: boolean, default: false}
          seed: {$ref: "#/$defs/seed", default: 20261214}
      morris:
        type: object
        additionalProperties: false
        required: [trajectories]
        properties:
          trajectories: {type: integer, minimum: 2}
          levels: {type: integer, minimum: 2, default: 4}
          seed: {$ref: "#/$defs/seed", default: 20261214}
  histories:
    description: single runs whose time histories are kept
    type: array
    default: []
    items:
      type: object
      additionalProperties: false
      required: [name, depth_mm, wavelength_m, axle_load_t, speed_kmh]
      properties:
        name: {type: string, pattern: "^[A-Za-z0-9][A-Za-z0-9_.-]*$"}
        depth_mm: {type: number}
        wavelength_m: {type: number}
        axle_load_t: {type: number}
        speed_kmh: {type: number}
  shard_size:
    description: runs per simulate job
    type: integer
    minimum: 1
    default: 40
  allow_incomplete_sobol:
    description: compute Sobol indices even if some Sobol runs failed
    type: boolean
    default: false
  budget:
    description: the most one run may cost, checked before any work
    type: object
    additionalProperties: false
    default: {}
    properties:
      max_steps: {type: integer, minimum: 1, default: 200000}
      max_memory_mb: {type: number, exclusiveMinimum: 0, default: 2000}
