openapi: 3.1.0
info:
  title: ringpack
  version: 0.1.0
  description: |
    Piston top compression ring design: friction, sealing and emissions of a ring
    design over a full engine cycle. Every error is RFC 9457 problem+json.
    Optimisations run as jobs stored in the data directory; a restart resumes
    them.
servers:
  - url: http://127.0.0.1:8080
security:
  - {}
  - bearer: []
paths:
  /healthz:
    get:
      summary: Liveness, and how many workers are busy.
      operationId: healthz
      responses:
        "200":
          description: The service runs.
          content:
            application/json:
              schema:
                type: object
                required: [status, workers, workers_busy]
                properties:
                  status: {type: string, const: ok}
                  workers: {type: integer, minimum: 1}
                  workers_busy: {type: integer, minimum: 0}
  /metrics:
    get:
      summary: Counters and gauges in the Prometheus text format.
      operationId: metrics
      responses:
        "200":
          description: Prometheus exposition format 0.0.4.
          content:
            text/plain:
              schema: {type: string}
  /v1/presets:
    get:
      summary: The built-in engines with their defaults and data sources.
      operationId: listPresets
      responses:
        "200":
          description: Every preset.
          content:
            application/json:
              schema:
                type: object
                required: [presets]
                properties:
                  presets:
                    type: array
                    items: {$ref: "#/components/schemas/Preset"}
  /v1/presets/{name}:
    get:
      summary: One preset.
      operationId: getPreset
      parameters:
        - name: name
          in: path
          required: true
          schema: {type: string, enum: [turnbull2021-si, diesel-95x117, wolff-marine-2s]}
      responses:
        "200":
          description: The preset.
          content:
            application/json:
              schema: {$ref: "#/components/schemas/Preset"}
        "404": {$ref: "#/components/responses/Problem"}
  /v1/evaluations:
    post:
      summary: Evaluate one design over a full engine cycle (the request of `ringpack eval`).
      operationId: evaluate
      requestBody:
        required: true
        content:
          application/json:
            schema: {$ref: "#/components/schemas/EvaluationRequest"}
      responses:
        "200":
          description: Summary, diagnostics and (when asked for) traces. The store keeps the request and the response; Content-Location names them.
          headers:
            Content-Location:
              description: The stored evaluation, /v1/evaluations/{id}.
              schema: {type: string}
          content:
            application/json:
              schema: {$ref: "#/components/schemas/EvaluationResponse"}
        "400": {$ref: "#/components/responses/Problem"}
        "413": {$ref: "#/components/responses/Problem"}
        "415": {$ref: "#/components/responses/Problem"}
        "422": {$ref: "#/components/responses/Problem"}
        "503": {$ref: "#/components/responses/Busy"}
        "504": {$ref: "#/components/responses/Problem"}
  /v1/evaluations/batch:
    post:
      summary: Evaluate many designs in parallel (sweeps from design tools).
      operationId: evaluateBatch
      requestBody:
        required: true
        content:
          application/json:
            schema:
              type: object
              required: [requests]
              additionalProperties: false
              properties:
                requests:
                  type: array
                  minItems: 1
                  maxItems: 256
                  items: {$ref: "#/components/schemas/EvaluationRequest"}
      responses:
        "200":
          description: One result per request, in order; each its own status.
          content:
            application/json:
              schema:
                type: object
                required: [results]
                properties:
                  results:
                    type: array
                    items:
                      type: object
                      required: [status]
                      properties:
                        status: {type: integer, enum: [200, 422]}
                        location: {type: string, description: "The stored evaluation, /v1/evaluations/{id} (status 200)"}
                        response: {$ref: "#/components/schemas/EvaluationResponse"}
                        problem: {$ref: "#/components/schemas/Problem"}
        "400": {$ref: "#/components/responses/Problem"}
        "413": {$ref: "#/components/responses/Problem"}
        "422": {$ref: "#/components/responses/Problem"}
        "503": {$ref: "#/components/responses/Busy"}
        "504": {$ref: "#/components/responses/Problem"}
  /v1/evaluations/{id}:
    parameters:
      - {name: id, in: path, required: true, schema: {type: string}}
    get:
      summary: A stored evaluation (of the token), its request and response.
      operationId: getEvaluation
      responses:
        "200":
          description: The evaluation as it was answered.
          content:
            application/json:
              schema:
                type: object
                required: [id, request, response, created_at]
                properties:
                  id: {type: integer}
                  request: {type: object}
                  response: {$ref: "#/components/schemas/EvaluationResponse"}
                  created_at: {type: string, format: date-time}
        "404": {$ref: "#/components/responses/Problem"}
  /v1/optimisations:
    post:
      summary: Queue an optimisation (the request of `ringpack optimise`); it survives restarts.
      operationId: submitOptimisation
      requestBody:
        required: true
        content:
          application/json:
            schema: {$ref: "#/components/schemas/OptimisationRequest"}
      responses:
        "202":
          description: Queued; its URL in Location.
          headers:
            Location:
              schema: {type: string}
          content:
            application/json:
              schema:
                type: object
                required: [id, status]
                properties:
                  id: {type: string}
                  status: {type: string, const: queued}
        "400": {$ref: "#/components/responses/Problem"}
        "401": {$ref: "#/components/responses/Problem"}
        "413": {$ref: "#/components/responses/Problem"}
        "422": {$ref: "#/components/responses/Problem"}
        "429": {$ref: "#/components/responses/Busy"}
    get:
      summary: Every optimisation (of the token), newest first.
      operationId: listOptimisations
      responses:
        "200":
          description: The jobs.
          content:
            application/json:
              schema:
                type: object
                required: [optimisations]
                properties:
                  optimisations:
                    type: array
                    items:
                      type: object
                      required: [id, status, created_at, updated_at]
                      properties:
                        id: {type: string}
                        status: {$ref: "#/components/schemas/JobStatus"}
                        created_at: {type: string, format: date-time}
                        updated_at: {type: string, format: date-time}
  /v1/optimisations/{id}:
    parameters:
      - {name: id, in: path, required: true, schema: {type: string}}
    get:
      summary: One optimisation, its progress and (when done) its result.
      operationId: getOptimisation
      responses:
        "200":
          description: The job.
          content:
            application/json:
              schema: {$ref: "#/components/schemas/Job"}
        "404": {$ref: "#/components/responses/Problem"}
        "410": {$ref: "#/components/responses/Cancelled"}
    delete:
      summary: Cancel a queued or running optimisation. It is gone from then on (410), its problem saying it was cancelled; the list still shows it.
      operationId: cancelOptimisation
      responses:
        "200":
          description: Cancelled.
          content:
            application/json:
              schema:
                type: object
                required: [id, status]
                properties:
                  id: {type: string}
                  status: {type: string, const: cancelled}
        "404": {$ref: "#/components/responses/Problem"}
        "409": {$ref: "#/components/responses/Problem"}
        "410": {$ref: "#/components/responses/Cancelled"}
  /v1/optimisations/{id}/events:
    parameters:
      - {name: id, in: path, required: true, schema: {type: string}}
      - {name: Last-Event-ID, in: header, required: false, schema: {type: integer, minimum: 0, maximum: 9223372036854775807}}
    get:
      summary: Server-sent events of the job's progress, each with its sequence number as id; a reconnect with Last-Event-ID replays what it missed. The stream ends when the job is done.
      operationId: optimisationEvents
      responses:
        "200":
          description: An event stream; each event's data is a JSON object (status, or run, iteration and objective; done true on the last).
          content:
            text/event-stream:
              schema:
                type: object
                required: [id, data]
                properties:
                  id: {type: string, pattern: "^[0-9]+$"}
                  event: {type: string}
                  data: {type: string, contentMediaType: application/json}
        "400": {$ref: "#/components/responses/Problem"}
        "404": {$ref: "#/components/responses/Problem"}
        "410": {$ref: "#/components/responses/Cancelled"}
components:
  securitySchemes:
    bearer:
      type: http
      scheme: bearer
      description: Required on every route but /healthz when the service runs with RINGPACK_API_TOKENS.
  responses:
    Problem:
      description: An RFC 9457 problem.
      content:
        application/problem+json:
          schema: {$ref: "#/components/schemas/Problem"}
    Cancelled:
      description: The optimisation was cancelled (DELETE); the problem's `job` carries its id, status, last progress and times.
      content:
        application/problem+json:
          schema:
            allOf:
              - {$ref: "#/components/schemas/Problem"}
              - type: object
                required: [job]
                properties:
                  job:
                    type: object
                    required: [id, status]
                    properties:
                      id: {type: string}
                      status: {type: string, const: cancelled}
                      progress: {description: The last progress event}
                      created_at: {type: string, format: date-time}
                      updated_at: {type: string, format: date-time}
    Busy:
      description: Every worker is busy; retry after the given seconds.
      headers:
        Retry-After:
          schema: {type: integer}
      content:
        application/problem+json:
          schema: {$ref: "#/components/schemas/Problem"}
  schemas:
    Problem:
      type: object
      required: [type, title, status, detail]
      properties:
        type: {type: string, description: "/problems/<kind>"}
        title: {type: string}
        status: {type: integer}
        detail: {type: string}
        field: {type: string, description: JSON path of the offending input}
        value: {description: The offending value, when there is one}
        allowed: {description: The allowed range or set}
    Preset:
      type: object
      required: [name, description, source]
      properties:
        name: {type: string}
        description: {type: string}
        source: {type: string}
      additionalProperties: true
    EvaluationRequest:
      type: object
      additionalProperties: false
      description: |
        Every part optional, each field defaulting from the preset (null is the
        same as absent). The schema gives each field's type and its fixed range;
        what a schema cannot say is checked by the service and refused with 422
        naming the field: ranges that depend on the preset or on other fields
        (the barrel offset within 90 % of the face, the end gap below 5 % of the
        bore's circumference, a ring that butts when hot, the spark-ignition
        emission inputs only on a spark-ignition preset, the AFR range of the
        preset's fuel, `afr` and `equivalence_ratio` not both, deactivated
        cylinders fewer than the cylinders, traces of equal length ascending
        within one cycle, a complete set of oil viscosity constants;
        `operating.bore_distortion`, `solver.circumferential_nodes` and
        `solver.film_2d_crank_deg` only with `solver.fidelity` = 2d, each
        distortion order once, at least 4 film stations per wavelength of the
        highest order, the 2d crank angles within one cycle, a hot end gap that
        stays open where the 2d bore's thermal taper narrows it), and a
        work estimate above the service's `--max-work`.
      properties:
        preset: {$ref: "#/components/schemas/PresetName"}
        design: {$ref: "#/components/schemas/Design"}
        operating: {$ref: "#/components/schemas/Operating"}
        solver: {$ref: "#/components/schemas/Solver"}
        include_traces: {type: [boolean, "null"]}
    PresetName:
      type: [string, "null"]
      enum: [turnbull2021-si, diesel-95x117, wolff-marine-2s, null]
    Design:
      type: [object, "null"]
      additionalProperties: false
      description: The ring design variables.
      properties:
        barrel_offset_um: {type: [number, "null"], minimum: -13500, maximum: 13500, description: "Barrel apex offset from the face centre [um], + toward the chamber; within 45 % of the axial height either side"}
        axial_height_mm: {type: [number, "null"], minimum: 0.3, maximum: 30, description: "Axial height [mm]"}
        tension_n: {type: [number, "null"], minimum: 0.5, maximum: 5000, description: "Tangential tension [N]"}
        end_gap_mm: {type: [number, "null"], minimum: 0.01, maximum: 50, description: "Cold end gap [mm]; at most 5 % of the bore's circumference"}
        crown_height_um: {type: [number, "null"], minimum: 0.5, maximum: 200, description: "Crown height [um]"}
    Trace:
      type: [object, "null"]
      additionalProperties: false
      required: [crank_deg, pressure_bar]
      description: A pressure trace over one cycle, crank angles ascending.
      properties:
        crank_deg: {type: array, minItems: 3, maxItems: 100000, items: {type: number, minimum: 0, maximum: 720}}
        pressure_bar: {type: array, minItems: 3, maxItems: 100000, items: {type: number, minimum: 0.05, maximum: 500}}
    Temperature:
      type: number
      minimum: -40
      maximum: 400
    Liner:
      description: "Liner temperature [deg C]: uniform, linear from the ring's TDC to its BDC position, or a table against the ring's distance below TDC [mm]."
      anyOf:
        - {type: "null"}
        - {$ref: "#/components/schemas/Temperature"}
        - type: object
          additionalProperties: false
          required: [top, bottom]
          properties:
            top: {$ref: "#/components/schemas/Temperature"}
            bottom: {$ref: "#/components/schemas/Temperature"}
        - type: object
          additionalProperties: false
          required: [position_mm, temperature]
          properties:
            position_mm: {type: array, minItems: 2, items: {type: number, minimum: 0}}
            temperature: {type: array, minItems: 2, items: {$ref: "#/components/schemas/Temperature"}}
    Oil:
      description: A named oil or explicit properties (unset ones from the preset's oil).
      anyOf:
        - {type: "null"}
        - {type: string, enum: [sae10w40, sae20w40]}
        - type: object
          additionalProperties: false
          properties:
            vogel_a_mpa_s: {type: [number, "null"], minimum: 0.000001, maximum: 1000}
            vogel_b_c: {type: [number, "null"], minimum: 0, maximum: 10000}
            vogel_c_c: {type: [number, "null"], minimum: 41, maximum: 1000}
            viscosity_mpa_s: {type: [number, "null"], minimum: 0.1, maximum: 10000}
            temperature_viscosity_per_k: {type: [number, "null"], minimum: 0.0001, maximum: 0.2}
            reference_temperature_c: {type: [number, "null"], minimum: -40, maximum: 300}
            density_kg_m3: {type: [number, "null"], minimum: 600, maximum: 1200}
            pressure_viscosity_per_gpa: {type: [number, "null"], minimum: 0, maximum: 60}
            thermal_expansion_per_k: {type: [number, "null"], minimum: 0, maximum: 0.002}
            eyring_stress_mpa: {type: [number, "null"], minimum: 0.05, maximum: 100}
    Operating:
      type: [object, "null"]
      additionalProperties: false
      description: The operating point.
      properties:
        speed_rpm: {type: [number, "null"], minimum: 10, maximum: 12000}
        oil: {$ref: "#/components/schemas/Oil"}
        liner_temperature_c: {$ref: "#/components/schemas/Liner"}
        pressure_trace: {$ref: "#/components/schemas/Trace"}
        motored_pressure_trace: {$ref: "#/components/schemas/Trace"}
        peak_pressure_bar: {type: [number, "null"], minimum: 2, maximum: 400}
        intake_pressure_bar: {type: [number, "null"], minimum: 0.2, maximum: 10}
        oil_supply_um: {type: [number, "null"], minimum: 0.01, maximum: 1000, description: "Oil layer on the liner ahead of the ring [um] (it brings u h_oil into the gap; the leading edge's gas acts on its meniscus); absent: fully flooded"}
        liner_oil: {type: [string, "null"], enum: [uniform, tracked, null], description: "With oil_supply_um: uniform (default, the layer on every stroke) or tracked (the layer on the downstrokes; on the upstrokes what the ring left itself, per liner position)"}
        below_ring_pressure_fraction: {type: [number, "null"], minimum: 0, maximum: 1}
        crankcase_pressure_bar: {type: [number, "null"], minimum: 0.3, maximum: 10}
        below_ring_pressure_trace: {$ref: "#/components/schemas/Trace"}
        ring_temperature_c: {type: [number, "null"], minimum: -40, maximum: 500}
        piston_temperature_c: {type: [number, "null"], minimum: -40, maximum: 600}
        afr: {type: [number, "null"], exclusiveMinimum: 0, description: "Air-fuel ratio (spark ignition): equivalence ratio 0.7 to 1.4 of the preset's fuel"}
        equivalence_ratio: {type: [number, "null"], minimum: 0.7, maximum: 1.4}
        mbtd_deg: {type: [number, "null"], minimum: -10, maximum: 20}
        egr_percent: {type: [number, "null"], minimum: 0, maximum: 15}
        residual_gas_fraction: {type: [number, "null"], minimum: 0, maximum: 0.3}
        cylinder_mode: {type: [string, "null"], enum: [normal, cda_active, cda_deactivated, null]}
        engine:
          type: [object, "null"]
          additionalProperties: false
          properties:
            cylinders: {type: [integer, "null"], minimum: 1, maximum: 32}
            deactivated: {type: [integer, "null"], minimum: 0, maximum: 31}
        bore_distortion:
          type: [array, "null"]
          maxItems: 8
          description: |
            Out-of-roundness of the bore, Fourier orders of its radius (theta from
            the ring's gap); needs solver.fidelity = 2d. Each order at most once.
          items:
            type: object
            additionalProperties: false
            required: [order, amplitude_um]
            properties:
              order: {type: integer, minimum: 2, maximum: 12}
              amplitude_um: {type: number, minimum: 0, maximum: 100, description: "Amplitude of the radius [um]; where the ring sits at TDC when amplitude_bdc_um is given"}
              amplitude_bdc_um: {type: [number, "null"], minimum: 0, maximum: 100, description: "Amplitude where the ring sits at BDC; linear in depth between"}
              phase_deg: {type: [number, "null"], minimum: -360, maximum: 360}
    Solver:
      type: [object, "null"]
      additionalProperties: false
      description: Numerical settings.
      properties:
        crank_step_deg: {type: [number, "null"], minimum: 0.05, maximum: 5}
        max_crank_step_deg: {type: [number, "null"], minimum: 0.05, maximum: 20, description: "At least crank_step_deg"}
        axial_nodes: {type: [integer, "null"], minimum: 11, maximum: 2001}
        cavitation: {type: [string, "null"], enum: [jfo, reynolds, half_sommerfeld, open, null], description: "jfo (default, mass-conserving, gas-aware cavities), reynolds, half_sommerfeld, open (separation without reformation: the gas behind the ring fills the diverging side)"}
        asperity_model: {type: [string, "null"], enum: [exact, polynomial, power_law, null]}
        max_cycles: {type: [integer, "null"], minimum: 1, maximum: 50, description: "Cycles allowed to reach periodicity (default 12)"}
        periodic_tolerance: {type: [number, "null"], minimum: 1.0e-9, maximum: 0.1}
        cavitation_pressure_kpa: {type: [number, "null"], minimum: 0, maximum: 500, description: "A fixed cavity pressure, overriding the gas-aware default (a closed cavity at 101.325 kPa but never above the gas around the ring; one open to a ring edge at that edge's gas pressure)"}
        gas_model: {type: [string, "null"], enum: [coupled, uncoupled, null]}
        gas_substep_deg: {type: [number, "null"], minimum: 0.01, maximum: 2, description: "Largest sub-step of the gas model and the ring lift [deg] (default 0.0625)"}
        fidelity: {type: [string, "null"], enum: ["1d", "2d", null], description: "1d (default): axisymmetric film; 2d: the film at stations around the ring, the ring bent into its bore"}
        circumferential_nodes: {type: [integer, "null"], minimum: 8, maximum: 96, description: "2d only: film stations around the ring (default 24, or 4 per wavelength of the highest distortion order when that is more); at least 4 x that order"}
        film_2d_crank_deg:
          type: [array, "null"]
          minItems: 1
          maxItems: 16
          items: {type: number, minimum: 0, maximum: 720}
          description: "2d only: crank angles of the circumferential film (default 0, 15, 90, 180, and 540 on a four-stroke); within one cycle (360 on a two-stroke)"
    JobStatus:
      type: string
      enum: [queued, running, succeeded, failed, cancelled]
    Job:
      type: object
      required: [id, status, created_at, updated_at]
      properties:
        id: {type: string}
        status: {$ref: "#/components/schemas/JobStatus"}
        progress: {description: The last progress event}
        result: {description: The optimisation result when succeeded}
        error: {type: [string, "null"]}
        created_at: {type: string, format: date-time}
        updated_at: {type: string, format: date-time}
    OptimisationRequest:
      type: object
      required: [variables]
      additionalProperties: false
      description: |
        The request of `ringpack optimise` (README, "Optimising a design"). As in
        an evaluation, what depends on other fields is checked by the service
        (422): variables and constraint fields that name design and summary
        fields, bounds inside the design ranges, min below max, `pareto` with
        `sqp` or `nsga2` only.
      properties:
        preset: {$ref: "#/components/schemas/PresetName"}
        operating: {$ref: "#/components/schemas/Operating"}
        operating_points:
          type: [array, "null"]
          minItems: 1
          maxItems: 20
          items:
            type: object
            description: An operating point with an optional weight (default 1).
        design: {$ref: "#/components/schemas/Design"}
        solver: {$ref: "#/components/schemas/Solver"}
        variables:
          type: object
          minProperties: 1
          propertyNames: {enum: [barrel_offset_um, axial_height_mm, tension_n, end_gap_mm, crown_height_um]}
          additionalProperties:
            type: object
            additionalProperties: false
            properties:
              min: {type: [number, "null"]}
              max: {type: [number, "null"]}
        objective: {type: [string, "null"], description: "A summary field, minimised (default total_loss_power_w)"}
        constraints:
          type: array
          items:
            type: object
            required: [field]
            additionalProperties: false
            properties:
              field: {type: string}
              min: {type: [number, "null"]}
              max: {type: [number, "null"]}
        pareto:
          type: [object, "null"]
          required: [objectives, points]
          additionalProperties: false
          properties:
            objectives: {type: array, items: {type: string}, minItems: 2, maxItems: 2}
            points: {type: integer, minimum: 2, maximum: 50}
            reference: {type: [array, "null"], items: {type: number}, minItems: 2, maxItems: 2}
        method: {type: [string, "null"], enum: [sqp, nelder_mead, particle_swarm, nsga2, null]}
        max_evaluations: {type: [integer, "null"], minimum: 10, maximum: 100000}
        seed: {type: [integer, "null"], minimum: 0, maximum: 18446744073709551615}
    EvaluationResponse:
      type: object
      required: [preset, design, summary, diagnostics]
      properties:
        preset: {type: string}
        design: {type: object}
        summary: {type: object}
        traces: {type: object}
        diagnostics:
          type: object
          description: |
            Convergence and validity. `valid` is true when the figures can be
            used as values: no failed step (film, gas, or any cylinder mode of an
            engine), a film mass balance within 1e-6 (jfo, open), friction that
            never aids the ring's motion (`friction_aiding_steps`,
            `friction_aiding_work_share`), and a periodic cycle or a reported
            orbit (`orbit_cycles`: 1 periodic, m > 1 an orbit of m cycles, 0
            neither). `failed_work_share` is the friction work at failed or
            fallback steps over the cycle's. Optimisations count an evaluation
            that is not valid as failed.
        engine: {type: object}
        circumferential:
          type: object
          description: |
            solver.fidelity = 2d: the stations (theta_deg from the gap), the
            conformability figure max_ring_bore_gap_um (the largest ring-bore gap
            over the cycle) with its crank angle, min_contact_share,
            max_face_leak_area_mm2, the film around the ring at the chosen crank
            angles (snapshots: min_film_um, ring_bore_gap_um, film and asperity
            load and friction per station), per-step traces with include_traces,
            and the conformity solves' counts and largest violation.
