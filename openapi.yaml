openapi: 3.1.0
info:
  title: ringpack
  description: 'Piston top compression ring design: friction, sealing and emissions of a ring design over a full engine cycle. Every error is RFC 9457 problem+json. Optimisations run as jobs stored in the data directory; a restart resumes them.'
  version: 0.1.0
servers:
- url: http://127.0.0.1:8080
paths:
  /healthz:
    get:
      summary: Liveness, and how many workers are busy.
      operationId: healthz
      responses:
        '200':
          description: The service runs.
          content:
            application/json:
              schema:
                type: object
                required:
                - status
                - workers
                - workers_busy
                properties:
                  status:
                    type: string
                    enum:
                    - ok
                  workers:
                    type: integer
                    minimum: 1
                  workers_busy:
                    type: integer
                    minimum: 0
  /metrics:
    get:
      summary: Counters and gauges in the Prometheus text format.
      operationId: metrics
      responses:
        '200':
          description: Prometheus exposition format 0.0.4.
          content:
            text/plain:
              schema:
                type: string
  /v1/evaluations:
    post:
      summary: Evaluate one design over a full engine cycle (the request of `ringpack eval`).
      description: 'Every part of the request is optional, each field defaulting from the preset (null is the same as absent). The schema gives each field''s type and its fixed range; what a schema cannot say is checked by the service and refused with 422 naming the field: ranges that depend on the preset or on other fields (the barrel offset within 90 % of the face, the end gap below 5 % of the bore''s circumference, a ring that butts when hot, the spark-ignition emission inputs only on a spark-ignition preset, the AFR range of the preset''s fuel, `afr` and `equivalence_ratio` not both, deactivated cylinders fewer than the cylinders, traces of equal length (3 to 100000 points) ascending within one cycle, a complete set of oil viscosity constants; `operating.bore_distortion`, `solver.circumferential_nodes` and `solver.film_2d_crank_deg` only with `solver.fidelity` = 2d, each distortion order once, at least 4 film stations per wavelength of the highest order, the 2d crank angles within one cycle, a hot end gap that stays open where the 2d bore''s thermal taper narrows it), and a work estimate above the service''s `--max-work`.'
      operationId: evaluate
      requestBody:
        content:
          application/json:
            schema:
              $ref: '#/components/schemas/EvalRequest'
        required: true
      responses:
        '200':
          description: Summary, diagnostics and (when asked for) traces. The store keeps the request and the response; Content-Location names them.
          headers:
            Content-Location:
              schema:
                type: string
              description: The stored evaluation, /v1/evaluations/{id}, committed before the answer.
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/EvalResponse'
        '400':
          $ref: '#/components/responses/Problem'
        '413':
          $ref: '#/components/responses/Problem'
        '415':
          $ref: '#/components/responses/Problem'
        '422':
          $ref: '#/components/responses/Problem'
        '503':
          $ref: '#/components/responses/Busy'
        '504':
          $ref: '#/components/responses/Problem'
        '507':
          $ref: '#/components/responses/StoreFull'
  /v1/evaluations/batch:
    post:
      summary: Evaluate many designs in parallel (sweeps from design tools).
      operationId: evaluateBatch
      requestBody:
        content:
          application/json:
            schema:
              type: object
              required:
              - requests
              properties:
                requests:
                  type: array
                  items:
                    $ref: '#/components/schemas/EvalRequest'
                  maxItems: 256
                  minItems: 1
              additionalProperties: false
        required: true
      responses:
        '200':
          description: One result per request, in order; each its own status.
          content:
            application/json:
              schema:
                type: object
                required:
                - results
                properties:
                  results:
                    type: array
                    items:
                      type: object
                      required:
                      - status
                      properties:
                        location:
                          type: string
                          description: The stored evaluation, /v1/evaluations/{id} (status 200)
                        problem:
                          $ref: '#/components/schemas/Problem'
                        response:
                          $ref: '#/components/schemas/EvalResponse'
                        status:
                          type: integer
                          enum:
                          - 200
                          - 422
        '400':
          $ref: '#/components/responses/Problem'
        '413':
          $ref: '#/components/responses/Problem'
        '415':
          $ref: '#/components/responses/Problem'
        '422':
          $ref: '#/components/responses/Problem'
        '503':
          $ref: '#/components/responses/Busy'
        '504':
          $ref: '#/components/responses/Problem'
        '507':
          $ref: '#/components/responses/StoreFull'
  /v1/evaluations/{id}:
    parameters:
    - name: id
      in: path
      required: true
      schema:
        type: string
    get:
      summary: A stored evaluation (of the token), its request and response.
      operationId: getEvaluation
      responses:
        '200':
          description: The evaluation as it was answered.
          content:
            application/json:
              schema:
                type: object
                required:
                - id
                - request
                - response
                - created_at
                properties:
                  created_at:
                    type: string
                    format: date-time
                  id:
                    type: string
                    description: Opaque (a UUIDv7; the number of one stored before ids were opaque)
                  request:
                    $ref: '#/components/schemas/EvalRequest'
                  response:
                    $ref: '#/components/schemas/EvalResponse'
        '404':
          $ref: '#/components/responses/Problem'
  /v1/optimisations:
    get:
      summary: Every optimisation (of the token), newest first.
      operationId: listOptimisations
      responses:
        '200':
          description: The jobs.
          content:
            application/json:
              schema:
                type: object
                required:
                - optimisations
                properties:
                  optimisations:
                    type: array
                    items:
                      type: object
                      required:
                      - id
                      - status
                      - created_at
                      - updated_at
                      properties:
                        created_at:
                          type: string
                          format: date-time
                        id:
                          type: string
                        status:
                          $ref: '#/components/schemas/JobStatus'
                        updated_at:
                          type: string
                          format: date-time
    post:
      summary: Queue an optimisation (the request of `ringpack optimise`); it survives restarts.
      description: 'As in an evaluation, what depends on other fields is checked by the service (422): constraint fields and the objective that name numeric summary fields, bounds inside the design ranges, min below max, `operating` or `operating_points` (1 to 20, each weight positive) not both, `pareto` (2 to 50 points) with `sqp` or `nsga2` only, `max_evaluations` 10 to 100000 and at least what the method''s first step takes (1 + 2n evaluations for an SQP run in n variables, that for each point and end of an SQP front, 40 for NSGA-II).'
      operationId: submitOptimisation
      requestBody:
        content:
          application/json:
            schema:
              $ref: '#/components/schemas/OptimisationRequest'
        required: true
      responses:
        '202':
          description: Queued; its URL in Location.
          headers:
            Location:
              schema:
                type: string
          content:
            application/json:
              schema:
                type: object
                required:
                - id
                - status
                properties:
                  id:
                    type: string
                  status:
                    type: string
                    enum:
                    - queued
        '400':
          $ref: '#/components/responses/Problem'
        '401':
          $ref: '#/components/responses/Problem'
        '413':
          $ref: '#/components/responses/Problem'
        '415':
          $ref: '#/components/responses/Problem'
        '422':
          $ref: '#/components/responses/Problem'
        '429':
          $ref: '#/components/responses/Busy'
        '503':
          $ref: '#/components/responses/Busy'
        '507':
          $ref: '#/components/responses/StoreFull'
  /v1/optimisations/{id}:
    parameters:
    - name: id
      in: path
      required: true
      schema:
        type: string
    get:
      summary: One optimisation, its progress and (when done) its result.
      operationId: getOptimisation
      responses:
        '200':
          description: The job.
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Job'
        '404':
          $ref: '#/components/responses/Problem'
        '410':
          $ref: '#/components/responses/Cancelled'
    delete:
      summary: Cancel a queued or running optimisation. It is gone from then on (410), its problem saying it was cancelled; the list still shows it.
      operationId: cancelOptimisation
      responses:
        '200':
          description: Cancelled.
          content:
            application/json:
              schema:
                type: object
                required:
                - id
                - status
                properties:
                  id:
                    type: string
                  status:
                    type: string
                    enum:
                    - cancelled
        '404':
          $ref: '#/components/responses/Problem'
        '409':
          $ref: '#/components/responses/Problem'
        '410':
          $ref: '#/components/responses/Cancelled'
        '503':
          $ref: '#/components/responses/Busy'
        '507':
          $ref: '#/components/responses/StoreFull'
  /v1/optimisations/{id}/events:
    parameters:
    - name: id
      in: path
      required: true
      schema:
        type: string
    - name: Last-Event-ID
      in: header
      required: false
      schema:
        type: integer
        maximum: 9223372036854775807
        minimum: 0
    get:
      summary: Server-sent events of the job's progress, each with its sequence number as id; a reconnect with Last-Event-ID replays what it missed. The stream ends when the job is done.
      operationId: optimisationEvents
      responses:
        '200':
          description: An event stream; each event's data is a JSON object (status, or run, iteration and objective; done true on the last).
          content:
            text/event-stream:
              schema:
                type: object
                required:
                - id
                - data
                properties:
                  data:
                    type: string
                    contentMediaType: application/json
                  event:
                    type: string
                  id:
                    type: string
                    pattern: ^[0-9]+$
        '400':
          $ref: '#/components/responses/Problem'
        '404':
          $ref: '#/components/responses/Problem'
        '410':
          $ref: '#/components/responses/Cancelled'
  /v1/presets:
    get:
      summary: The built-in engines with their defaults and data sources.
      operationId: listPresets
      responses:
        '200':
          description: Every preset.
          content:
            application/json:
              schema:
                type: object
                required:
                - presets
                properties:
                  presets:
                    type: array
                    items:
                      $ref: '#/components/schemas/Preset'
  /v1/presets/{name}:
    get:
      summary: One preset.
      operationId: getPreset
      parameters:
      - name: name
        in: path
        required: true
        schema:
          type: string
          enum:
          - turnbull2021-si
          - diesel-95x117
          - wolff-marine-2s
      responses:
        '200':
          description: The preset.
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Preset'
        '404':
          $ref: '#/components/responses/Problem'
components:
  schemas:
    AsperityInput:
      type: string
      description: Asperity model names.
      enum:
      - exact
      - polynomial
      - power_law
    BoreOrderInput:
      type: object
      description: One Fourier order of the bore's distortion, boundary units.
      required:
      - order
      - amplitude_um
      properties:
        amplitude_bdc_um:
          type:
          - number
          - 'null'
          format: double
          description: |-
            Amplitude where the ring sits at bottom dead centre [um]; between the two
            it varies linearly with the ring's depth. Absent: the same as
            `amplitude_um` (a distortion uniform along the bore).
          maximum: 100
          minimum: 0
        amplitude_um:
          type: number
          format: double
          description: |-
            Amplitude of the radius [um] (where the ring sits at top dead centre when
            `amplitude_bdc_um` is given; everywhere otherwise).
          maximum: 100
          minimum: 0
        order:
          type: integer
          format: int32
          description: Order k (2 to 12).
          maximum: 12
          minimum: 2
        phase_deg:
          type:
          - number
          - 'null'
          format: double
          description: 'Phase [deg]: the angle of a lobe from the ring''s gap.'
          maximum: 360
          minimum: -360
      additionalProperties: false
    Bounds:
      type: object
      description: Bounds of a variable.
      properties:
        max:
          type:
          - number
          - 'null'
          format: double
          description: 'Upper bound (default: from practice).'
        min:
          type:
          - number
          - 'null'
          format: double
          description: 'Lower bound (default: from practice).'
      additionalProperties: false
    CavitationInput:
      type: string
      description: Cavitation option names.
      enum:
      - jfo
      - reynolds
      - half_sommerfeld
      - open
    CdaPreset:
      type: object
      description: The engine around one cylinder, for cylinder deactivation (CDA).
      required:
      - cylinders
      - deactivated
      - coolant_temperature_c
      - trapped_charge_index
      properties:
        coolant_temperature_c:
          type: number
          format: double
          description: |-
            Coolant temperature [C]: the liner of a deactivated cylinder, and the base
            of the liner's temperature excess in a firing one.
        cylinders:
          type: integer
          format: int32
          description: Cylinders of the engine.
          minimum: 0
        deactivated:
          type: integer
          format: int32
          description: Cylinders deactivated under CDA.
          minimum: 0
        trapped_charge_index:
          type: number
          format: double
          description: Polytropic index of the charge trapped in a deactivated cylinder [-].
    CircumferentialOut:
      type: object
      description: What the `2d` fidelity adds (boundary units).
      required:
      - stations
      - theta_deg
      - max_ring_bore_gap_um
      - max_ring_bore_gap_crank_deg
      - min_contact_share
      - max_face_leak_area_mm2
      - snapshots
      - beam_nodes
      - conformity_solves
      - conformity_iterations
      - conformity_violation
      properties:
        beam_nodes:
          type: integer
          description: Beam nodes of the conformity solves.
          minimum: 0
        conformity_iterations:
          type: integer
          description: Their interior-point iterations in all.
          minimum: 0
        conformity_solves:
          type: integer
          description: Conformity problems solved (tabulated over back pressure and depth).
          minimum: 0
        conformity_violation:
          type: number
          format: double
          description: Largest violation of their contact conditions (relative).
        face_leak_area_mm2_trace:
          type:
          - array
          - 'null'
          items:
            type: number
            format: double
          description: |-
            Per crank step (with `include_traces`): the leakage area past the face
            [mm^2].
        max_face_leak_area_mm2:
          type: number
          format: double
          description: |-
            The largest leakage area past the face (the ring-bore gap around the
            ring) [mm^2].
        max_ring_bore_gap_crank_deg:
          type: number
          format: double
          description: Where it occurs [deg crank].
        max_ring_bore_gap_um:
          type: number
          format: double
          description: 'The conformability figure: the largest ring-bore gap over the cycle [um].'
        max_ring_bore_gap_um_trace:
          type:
          - array
          - 'null'
          items:
            type: number
            format: double
          description: 'Per crank step (with `include_traces`): the largest ring-bore gap [um].'
        min_contact_share:
          type: number
          format: double
          description: The least share of the ring in contact with the bore over the cycle [-].
        snapshots:
          type: array
          items:
            $ref: '#/components/schemas/SnapshotOut'
          description: The film around the ring at the chosen crank angles.
        stations:
          type: integer
          description: Film stations around the ring.
          minimum: 0
        theta_deg:
          type: array
          items:
            type: number
            format: double
          description: Station angles from the ring's gap [deg].
    CombustionPreset:
      type: object
      description: The single-zone combustion model's parameters (see [`crate::engine::SingleZone`]).
      required:
      - compression_ratio
      - intake_pressure_bar
      - exhaust_pressure_bar
      - peak_pressure_bar
      - ivc_deg
      - evo_deg
      - soc_deg
      - burn_duration_deg
      - gamma_compression
      - gamma_expansion
      properties:
        burn_duration_deg:
          type: number
          format: double
          description: Burn duration [deg].
        compression_ratio:
          type: number
          format: double
          description: Compression ratio [-].
        evo_deg:
          type: number
          format: double
          description: Exhaust opening [deg].
        exhaust_pressure_bar:
          type: number
          format: double
          description: Exhaust back pressure [bar].
        gamma_compression:
          type: number
          format: double
          description: Polytropic index of compression [-].
        gamma_expansion:
          type: number
          format: double
          description: Polytropic index of expansion [-].
        intake_pressure_bar:
          type: number
          format: double
          description: Intake (or scavenge) pressure [bar].
        ivc_deg:
          type: number
          format: double
          description: Inlet closure [deg].
        peak_pressure_bar:
          type: number
          format: double
          description: Peak fired pressure the heat release is calibrated to [bar].
        soc_deg:
          type: number
          format: double
          description: Start of combustion [deg].
    Constraint:
      type: object
      description: A constraint on a summary field, applied at every operating point.
      required:
      - field
      properties:
        field:
          $ref: '#/components/schemas/SummaryField'
          description: Summary field, e.g. `blowby_l_per_min`.
        max:
          type:
          - number
          - 'null'
          format: double
          description: At most this.
        min:
          type:
          - number
          - 'null'
          format: double
          description: At least this.
      additionalProperties: false
    CylinderModeInput:
      type: string
      description: Cylinder modes (docs/model.md §2).
      enum:
      - normal
      - cda_active
      - cda_deactivated
    DesignInput:
      type: object
      description: The ring design variables, boundary units; unset fields from the preset.
      properties:
        axial_height_mm:
          type:
          - number
          - 'null'
          format: double
          description: Axial height [mm].
          maximum: 30
          minimum: 0.3
        barrel_offset_um:
          type:
          - number
          - 'null'
          format: double
          description: Barrel apex offset from the face centre [um], + toward the chamber.
        crown_height_um:
          type:
          - number
          - 'null'
          format: double
          description: Crown height [um].
          maximum: 200
          minimum: 0.5
        end_gap_mm:
          type:
          - number
          - 'null'
          format: double
          description: |-
            Cold end gap [mm] (the gap as cut and measured in the ring's check gauge;
            the running gap is `summary.hot_end_gap_mm`).
          maximum: 50
          minimum: 0.01
        oil_ring_hot_gap_mm:
          type:
          - number
          - 'null'
          format: double
          description: |-
            Oil ring: end gap in the running engine [mm] (the marine engine: the gas
            model's one orifice for rings 3 and 4).
          maximum: 50
          minimum: 0.01
        oil_ring_tension_n:
          type:
          - number
          - 'null'
          format: double
          description: |-
            Oil ring: tangential tension of ring and expander [N] (the marine
            engine: of rings 3 and 4, each).
          maximum: 5000
          minimum: 0.5
        second_ring_hot_gap_mm:
          type:
          - number
          - 'null'
          format: double
          description: 'Second ring: end gap in the running engine [mm].'
          maximum: 50
          minimum: 0.01
        second_ring_tension_n:
          type:
          - number
          - 'null'
          format: double
          description: 'Second ring: tangential tension [N].'
          maximum: 5000
          minimum: 0.5
        tension_n:
          type:
          - number
          - 'null'
          format: double
          description: Tangential tension [N].
          maximum: 5000
          minimum: 0.5
      additionalProperties: false
    DesignPreset:
      type: object
      description: The default design of a preset.
      required:
      - barrel_offset_um
      - axial_height_mm
      - tension_n
      - end_gap_mm
      - crown_height_um
      properties:
        axial_height_mm:
          type: number
          format: double
          description: Axial height [mm].
        barrel_offset_um:
          type: number
          format: double
          description: Barrel (apex) offset [um], + toward the chamber.
        crown_height_um:
          type: number
          format: double
          description: Crown height of the barrel [um].
        end_gap_mm:
          type: number
          format: double
          description: Cold end gap [mm] (as cut; the running gap follows from the ring and liner temperatures).
        tension_n:
          type: number
          format: double
          description: Tangential tension [N].
    DesignResult:
      type: object
      description: One design with its summary at every operating point.
      required:
      - design
      - summary
      - feasible
      properties:
        design:
          $ref: '#/components/schemas/ResolvedDesign'
          description: The design (every field).
        feasible:
          type: boolean
          description: |-
            Every constraint met (to 1e-6, `FEASIBILITY_TOLERANCE`,
            of its scaled limit).
        max_violation:
          type:
          - number
          - 'null'
          format: double
          description: Largest scaled violation.
        summary:
          type: array
          items:
            $ref: '#/components/schemas/SummaryOut'
          description: The summary at each operating point.
    DiagnosticsOut:
      type: object
      description: Convergence and accuracy.
      required:
      - converged
      - cycles
      - wall_ms
      - crank_step_deg
      - max_crank_step_deg
      - steps_per_cycle
      - failed_steps
      - fallback_steps
      - newton_iterations
      - mean_newton_iterations_per_step
      - gas_failed_steps
      - max_coupling_iterations
      - orbit_cycles
      - friction_aiding_steps
      - friction_aiding_work_share
      - failed_work_share
      - valid
      - pack_failed_steps
      properties:
        converged:
          type: boolean
          description: All steps converged and the cycle is periodic.
        crank_step_deg:
          type: number
          format: double
          description: Crank step at the dead centres [deg].
        cycles:
          type: integer
          description: Cycles computed.
          minimum: 0
        failed_steps:
          type: integer
          description: |-
            Steps that did not converge (last cycle; with `operating.engine`, of
            every cylinder mode run).
          minimum: 0
        failed_work_share:
          type: number
          format: double
          description: Friction work at failed or fallback steps, over the cycle's [-].
        fallback_steps:
          type: integer
          description: Steps that needed the bracketed fallback (last cycle).
          minimum: 0
        friction_aiding_steps:
          type: integer
          description: Steps whose friction aided the ring's motion instead of resisting it.
          minimum: 0
        friction_aiding_work_share:
          type: number
          format: double
          description: Friction work done with the motion at those steps, over the cycle's [-].
        gas_failed_steps:
          type: integer
          description: Steps whose gas step did not converge (last cycle).
          minimum: 0
        gas_mass_balance_residual:
          type:
          - number
          - 'null'
          format: double
          description: |-
            Gas mass balance of the last cycle, |in - out - change stored| / flow
            (null with the uncoupled rule).
        liner_oil:
          oneOf:
          - type: 'null'
          - $ref: '#/components/schemas/LinerOilOut'
            description: |-
              With `operating.oil_supply_um`: the oil on the liner over the last cycle
              (whole ring).
        max_coupling_iterations:
          type: integer
          description: Most film-gas coupling iterations of one step (last cycle).
          minimum: 0
        max_coupling_residual:
          type:
          - number
          - 'null'
          format: double
          description: |-
            Largest residual of a step's last coupling iteration: the relative friction
            change, or, where the film was not solved again, the relative change of the
            pressures it sees.
        max_crank_step_deg:
          type: number
          format: double
          description: Crank step at mid-stroke [deg].
        max_load_residual:
          type:
          - number
          - 'null'
          format: double
          description: Largest relative load-balance residual (last cycle).
        max_mass_balance_residual:
          type:
          - number
          - 'null'
          format: double
          description: Largest relative film mass-balance residual (last cycle).
        mean_newton_iterations_per_step:
          type: number
          format: double
          description: Mean per step.
        newton_iterations:
          type: integer
          description: Newton iterations, all cycles.
          minimum: 0
        non_finite:
          type: array
          items:
            type: string
          description: |-
            Every figure of the response that is not a finite number (NaN or
            infinite, written as `null`), by its path: `summary.fmep_kpa`,
            `engine.friction_power_w`, `engine.modes[1].summary.min_film_um`,
            `traces.friction_n`, ... (absent when there is none). A response with
            one is neither valid nor converged.
        orbit_cycles:
          type: integer
          description: |-
            1: periodic; m > 1: an orbit of m cycles (the figures are of its last
            cycle); 0: neither within `solver.max_cycles`.
          minimum: 0
        pack_failed_steps:
          type: integer
          description: |-
            Steps of the last cycle at which a face of a ring below the top ring did
            not converge (counted against `valid` and `converged`).
          minimum: 0
        pack_max_mass_balance_residual:
          type:
          - number
          - 'null'
          format: double
          description: |-
            Largest film mass-balance residual of the faces of the rings below the
            top ring (last cycle; relative).
        periodicity_residual:
          type:
          - number
          - 'null'
          format: double
          description: Relative change over the last cycle.
        steps_per_cycle:
          type: integer
          description: Steps per cycle (the traces have one entry per step).
          minimum: 0
        valid:
          type: boolean
          description: |-
            The figures can be used as values: no failed step (film, gas or any
            cylinder mode of an engine), friction that never aids the motion, a
            periodic cycle or a reported orbit, and every figure finite
            (`non_finite` empty).
        wall_ms:
          type: number
          format: double
          description: Wall time [ms].
    EngineInput:
      type: object
      description: The engine around the cylinder.
      properties:
        cylinders:
          type:
          - integer
          - 'null'
          format: int32
          description: 'Cylinders (1-32; default: the preset''s).'
          maximum: 32
          minimum: 1
        deactivated:
          type:
          - integer
          - 'null'
          format: int32
          description: 'Deactivated cylinders (0 to cylinders - 1; default: the preset''s CDA).'
          minimum: 0
      additionalProperties: false
    EngineOut:
      type: object
      description: |-
        The engine's figures: its cylinders in their modes, summed at equal brake
        output (module doc of `evaluate_engine`).
      required:
      - cylinders
      - deactivated
      - total_loss_power_w
      - friction_power_w
      - gas_leakage_power_w
      - pack_friction_power_w
      - pack_total_loss_power_w
      - modes
      properties:
        co_g_per_h:
          type:
          - number
          - 'null'
          format: double
          description: Engine-out CO, HC and NOx [g/h].
        cylinders:
          type: integer
          format: int32
          description: Cylinders, and how many are deactivated.
          minimum: 0
        deactivated:
          type: integer
          format: int32
          minimum: 0
        friction_power_w:
          type: number
          format: double
          description: Friction of all top rings [W].
        fuel_g_per_h:
          type:
          - number
          - 'null'
          format: double
          description: |-
            Fuel the engine burns [g/h] (null for compression ignition, as are the
            emissions).
        gas_leakage_power_w:
          type: number
          format: double
          description: Gas leakage of all top rings [W].
        hc_g_per_h:
          type:
          - number
          - 'null'
          format: double
        modes:
          type: array
          items:
            $ref: '#/components/schemas/ModeOut'
          description: |-
            Each cylinder mode evaluated: its cylinder count and summary (`normal` is
            also the reference of a CDA engine's fuel).
        nox_g_per_h:
          type:
          - number
          - 'null'
          format: double
        pack_friction_power_w:
          type: number
          format: double
          description: |-
            Friction of every ring of every cylinder (the top ring and the rings
            below it) [W].
        pack_total_loss_power_w:
          type: number
          format: double
          description: |-
            The whole packs' friction plus the gas leakage [W]. (The fuel's CDA
            penalty stays on the top rings' losses, `total_loss_power_w`, as seed 000
            defines it.)
        total_loss_power_w:
          type: number
          format: double
          description: Friction plus gas leakage of all top rings [W].
    EvalRequest:
      type: object
      description: One evaluation request (`ringpack eval`, `POST /v1/evaluations`).
      properties:
        design:
          oneOf:
          - type: 'null'
          - $ref: '#/components/schemas/DesignInput'
            description: Design; unset fields from the preset.
        include_traces:
          type:
          - boolean
          - 'null'
          description: Return the traces over the cycle.
        operating:
          oneOf:
          - type: 'null'
          - $ref: '#/components/schemas/OperatingInput'
            description: Operating point; unset fields from the preset.
        preset:
          type:
          - string
          - 'null'
          description: Preset name (default `turnbull2021-si`).
          enum:
          - turnbull2021-si
          - diesel-95x117
          - wolff-marine-2s
          - null
        solver:
          oneOf:
          - type: 'null'
          - $ref: '#/components/schemas/SolverInput'
            description: Solver settings.
      additionalProperties: false
    EvalResponse:
      type: object
      description: The response.
      required:
      - preset
      - design
      - summary
      - diagnostics
      properties:
        circumferential:
          oneOf:
          - type: 'null'
          - $ref: '#/components/schemas/CircumferentialOut'
            description: |-
              `solver.fidelity = 2d`: the circumferential film and the ring's
              conformability.
        design:
          $ref: '#/components/schemas/ResolvedDesign'
          description: Design used.
        diagnostics:
          $ref: '#/components/schemas/DiagnosticsOut'
          description: Diagnostics.
        engine:
          oneOf:
          - type: 'null'
          - $ref: '#/components/schemas/EngineOut'
            description: The engine's sums (with `operating.engine`).
        pack:
          type: array
          items:
            $ref: '#/components/schemas/PackRingOut'
          description: |-
            Each ring below the top ring over the cycle (second, oil; the marine
            engine: second, third, fourth).
        preset:
          type: string
          description: Preset used.
        summary:
          $ref: '#/components/schemas/SummaryOut'
          description: Headline figures.
        traces:
          oneOf:
          - type: 'null'
          - $ref: '#/components/schemas/TracesOut'
            description: Traces (when asked for).
    FacePreset:
      type: object
      description: |-
        The face of a ring (or of one land of an oil ring), a parabolic barrel
        (boundary units; see [`crate::ring::BarrelProfile`]).
      required:
      - crown_height_um
      - barrel_offset_um
      properties:
        barrel_offset_um:
          type: number
          format: double
          description: Apex offset from the face centre [um], + toward the chamber.
        crown_height_um:
          type: number
          format: double
          description: Crown height over the half width [um].
    FidelityInput:
      type: string
      description: Fidelity names.
      enum:
      - 1d
      - 2d
    GasModelInput:
      type: string
      description: Gas model names.
      enum:
      - coupled
      - uncoupled
    HistoryEntry:
      type: object
      description: The run's course at one iterate.
      required:
      - iteration
      - evaluations
      properties:
        evaluations:
          type: integer
          description: Evaluations spent so far.
          minimum: 0
        iteration:
          type: integer
          format: int64
          description: 'Iteration (0: the start).'
          minimum: 0
        kkt_residual:
          type:
          - number
          - 'null'
          format: double
        max_violation:
          type:
          - number
          - 'null'
          format: double
        objective:
          type:
          - number
          - 'null'
          format: double
          description: Objective, largest violation and KKT residual there.
    Hypervolume:
      type: object
      description: The hypervolume of a two-objective front (heuropt's `hypervolume_2d`).
      required:
      - value
      - reference
      properties:
        reference:
          type: array
          items:
            type: number
            format: double
          description: The reference point.
          maxItems: 2
          minItems: 2
        value:
          type: number
          format: double
          description: The area dominated by the front up to the reference point.
    Job:
      type: object
      required:
      - id
      - status
      - created_at
      - updated_at
      properties:
        created_at:
          type: string
          format: date-time
        error:
          type:
          - string
          - 'null'
        id:
          type: string
        progress:
          description: The last progress event
        result:
          oneOf:
          - type: 'null'
          - $ref: '#/components/schemas/OptimisationResult'
          description: The optimisation result when succeeded
        status:
          $ref: '#/components/schemas/JobStatus'
        updated_at:
          type: string
          format: date-time
    JobStatus:
      type: string
      enum:
      - queued
      - running
      - succeeded
      - failed
      - cancelled
    LinearLiner:
      type: object
      description: Linear liner temperature [deg C].
      required:
      - top
      - bottom
      properties:
        bottom:
          type: number
          format: double
          description: At the ring's BDC position.
          maximum: 400
          minimum: -40
        top:
          type: number
          format: double
          description: At the ring's TDC position.
          maximum: 400
          minimum: -40
      additionalProperties: false
    LinerInput:
      oneOf:
      - type: number
        format: double
        description: Uniform [deg C].
        maximum: 400
        minimum: -40
      - $ref: '#/components/schemas/LinearLiner'
        description: Linear from the top (ring at TDC) to the bottom (ring at BDC) [deg C].
      - $ref: '#/components/schemas/TableLiner'
        description: Table [mm, deg C].
      description: |-
        Liner temperature: a number (uniform), `{top, bottom}` (linear along the stroke)
        or `{position_mm, temperature}` (a table against the ring's distance below its
        TDC position), all in deg C.
    LinerOilInput:
      type: string
      description: How the oil on the liner is given.
      enum:
      - uniform
      - tracked
    LinerOilOut:
      type: object
      description: |-
        The oil the ring met, took and left over the last cycle, whole ring
        (src/cycle/liner_oil.rs).
      required:
      - laid_mg_per_cycle
      - met_mg_per_cycle
      - taken_mg_per_cycle
      - left_mg_per_cycle
      - to_top_land_mg_per_cycle
      - to_rings_below_mg_per_cycle
      - liner_residual
      - ring_residual
      properties:
        laid_mg_per_cycle:
          type: number
          format: double
          description: Laid on the liner by the downstrokes [mg/cycle].
        left_mg_per_cycle:
          type: number
          format: double
          description: Let out of the film's trailing edge [mg/cycle].
        liner_residual:
          type: number
          format: double
          description: '|laid - met on the liner - change of the liner''s oil| / laid [-].'
        met_mg_per_cycle:
          type: number
          format: double
          description: |-
            Met: the rings' supply on the downstrokes, its own oil on the upstrokes
            [mg/cycle].
        ring_residual:
          type: number
          format: double
          description: '|taken - left| / taken [-].'
        taken_mg_per_cycle:
          type: number
          format: double
          description: Taken into the film [mg/cycle].
        to_rings_below_mg_per_cycle:
          type: number
          format: double
          description: Passed to the rings below [mg/cycle].
        to_top_land_mg_per_cycle:
          type: number
          format: double
          description: Pushed ahead of the ring to TDC, onto the top land [mg/cycle].
    LowerRingsPreset:
      oneOf:
      - type: object
        description: A twin-land oil control ring below the third land.
        required:
        - oil_ring
        properties:
          oil_ring:
            $ref: '#/components/schemas/OilRingPreset'
            description: A twin-land oil control ring below the third land.
      - type: object
        description: |-
          Compression rings like the second ring (section, tension, face), the
          first below the third land, each next one a third land's height below
          the one before (the marine engine's rings 3 and 4).
        required:
        - compression_rings
        properties:
          compression_rings:
            type: object
            description: |-
              Compression rings like the second ring (section, tension, face), the
              first below the third land, each next one a third land's height below
              the one before (the marine engine's rings 3 and 4).
            required:
            - count
            properties:
              count:
                type: integer
                format: int32
                description: How many.
                minimum: 0
      description: The rings below the second ring.
    Method:
      type: string
      description: Optimisation methods.
      enum:
      - sqp
      - nelder_mead
      - particle_swarm
      - nsga2
    ModeOut:
      type: object
      description: One cylinder mode of the engine.
      required:
      - mode
      - cylinders
      - summary
      - converged
      - valid
      properties:
        converged:
          type: boolean
          description: Its run converged.
        cylinders:
          type: integer
          format: int32
          description: |-
            Cylinders of the engine in this mode (0 for the normal reference of a CDA
            engine).
          minimum: 0
        mode:
          $ref: '#/components/schemas/CylinderModeInput'
          description: The mode.
        summary:
          $ref: '#/components/schemas/SummaryOut'
          description: The summary of one such cylinder.
        valid:
          type: boolean
          description: Its figures can be used as values (see [`DiagnosticsOut::valid`]).
    OilInput:
      oneOf:
      - type: string
        description: '`sae10w40` or `sae20w40` (seed 001 Table 4).'
        enum:
        - sae10w40
        - sae20w40
      - $ref: '#/components/schemas/OilProperties'
        description: Explicit properties; unset ones default from the preset's oil.
      description: 'Oil: a name or explicit properties.'
    OilPreset:
      oneOf:
      - type: string
        description: A named oil (`sae10w40`, `sae20w40`).
      - $ref: '#/components/schemas/OilProperties'
        description: Explicit properties.
      description: The oil of a preset, as a request would name it.
    OilProperties:
      type: object
      description: |-
        Explicit lubricant properties in boundary units (the request's `operating.oil`
        object). Either the three Vogel constants or the Roelands triple
        (viscosity, reference temperature, temperature-viscosity coefficient).
      properties:
        density_kg_m3:
          type:
          - number
          - 'null'
          format: double
          description: Density at the reference temperature [kg/m^3].
          maximum: 1200
          minimum: 600
        eyring_stress_mpa:
          type:
          - number
          - 'null'
          format: double
          description: Eyring stress tau0 [MPa].
          maximum: 100
          minimum: 0.05
        pressure_viscosity_per_gpa:
          type:
          - number
          - 'null'
          format: double
          description: Pressure-viscosity coefficient alpha0 [1/GPa].
          maximum: 60
          minimum: 0
        reference_temperature_c:
          type:
          - number
          - 'null'
          format: double
          description: Reference temperature of viscosity (Roelands) and density [deg C].
          maximum: 300
          minimum: -40
        temperature_viscosity_per_k:
          type:
          - number
          - 'null'
          format: double
          description: Temperature-viscosity coefficient beta0 [1/K] (Roelands form).
          maximum: 0.2
          minimum: 0.0001
        thermal_expansion_per_k:
          type:
          - number
          - 'null'
          format: double
          description: Thermal expansion coefficient [1/K].
          maximum: 0.002
          minimum: 0
        viscosity_mpa_s:
          type:
          - number
          - 'null'
          format: double
          description: Viscosity at the reference temperature [mPa s] (Roelands form).
          maximum: 10000
          minimum: 0.1
        vogel_a_mpa_s:
          type:
          - number
          - 'null'
          format: double
          description: Vogel A [mPa s] (seed 001 Table 4 gives it in Pa s).
          maximum: 1000
          minimum: 1e-6
        vogel_b_c:
          type:
          - number
          - 'null'
          format: double
          description: Vogel B [deg C].
          maximum: 10000
          minimum: 0
        vogel_c_c:
          type:
          - number
          - 'null'
          format: double
          description: Vogel C [deg C].
          maximum: 1000
          minimum: 41
        volatile_boiling_point_c:
          type:
          - number
          - 'null'
          format: double
          description: |-
            Normal boiling point of the oil's volatile pseudo-component [C]: its
            vapour pressure, and so its evaporation from the liner
            (`cycle::pack_oil`).
          maximum: 700
          minimum: 200
      additionalProperties: false
    OilRingPreset:
      type: object
      description: |-
        A twin-land oil control ring: two narrow lands pressed on the liner by an
        expander (a coil spring or a U-flex), their contact pressure the ring's
        tangential tension over the lands' width, 2 F_t / (D (b_1 + b_2)).
      required:
      - axial_height_mm
      - tension_n
      - land_width_mm
      - land_spacing_mm
      - land_face
      properties:
        axial_height_mm:
          type: number
          format: double
          description: Axial height of the ring [mm].
        land_face:
          $ref: '#/components/schemas/FacePreset'
          description: Each land's face.
        land_spacing_mm:
          type: number
          format: double
          description: Distance between the lands' centres [mm].
        land_width_mm:
          type: number
          format: double
          description: Axial width of each land's running face [mm].
        tension_n:
          type: number
          format: double
          description: Tangential tension of ring and expander together [N].
    OperatingInput:
      type: object
      description: The operating point, boundary units.
      properties:
        afr:
          type:
          - number
          - 'null'
          format: double
          description: Air-fuel ratio [-] (spark ignition; or `equivalence_ratio`).
        below_ring_pressure_fraction:
          type:
          - number
          - 'null'
          format: double
          description: |-
            Uncoupled gas rule: fraction of the cylinder pressure's excess over the
            crankcase that acts below the ring [-].
          maximum: 1
          minimum: 0
        below_ring_pressure_trace:
          oneOf:
          - type: 'null'
          - $ref: '#/components/schemas/TraceInput'
            description: A below-ring pressure trace instead of the fraction.
        bore_distortion:
          type:
          - array
          - 'null'
          items:
            $ref: '#/components/schemas/BoreOrderInput'
          description: |-
            Out-of-roundness of the bore (Fourier orders of its radius); needs
            `solver.fidelity = 2d`. Absent: a round bore.
          maxItems: 8
        crankcase_pressure_bar:
          type:
          - number
          - 'null'
          format: double
          description: |-
            Crankcase pressure [bar]; on a two-stroke, the scavenge space below the
            piston (default: the intake pressure).
          maximum: 10
          minimum: 0.3
        cylinder_mode:
          oneOf:
          - type: 'null'
          - $ref: '#/components/schemas/CylinderModeInput'
            description: |-
              `normal` (default), `cda_active` (a firing cylinder of an engine under
              cylinder deactivation) or `cda_deactivated` (a shut one).
        egr_percent:
          type:
          - number
          - 'null'
          format: double
          description: Exhaust gas recirculation [% of the charge mass].
          maximum: 15
          minimum: 0
        engine:
          oneOf:
          - type: 'null'
          - $ref: '#/components/schemas/EngineInput'
            description: |-
              The engine: its cylinders and how many are deactivated. With it, the
              evaluation covers the engine (`engine` in the response).
        equivalence_ratio:
          type:
          - number
          - 'null'
          format: double
          description: Equivalence ratio AFR_stoich / AFR [-] (or `afr`).
          maximum: 1.4
          minimum: 0.7
        intake_pressure_bar:
          type:
          - number
          - 'null'
          format: double
          description: 'Built-in model: intake (or scavenge) pressure [bar].'
          maximum: 10
          minimum: 0.2
        liner_oil:
          oneOf:
          - type: 'null'
          - $ref: '#/components/schemas/LinerOilInput'
            description: |-
              With `oil_supply_um`: `uniform` (default: the ring meets that layer on
              every stroke) or `tracked` (it meets it on the downstrokes, and on the
              upstrokes what it left itself, per liner position).
        liner_temperature_c:
          oneOf:
          - type: 'null'
          - $ref: '#/components/schemas/LinerInput'
            description: Liner temperature [deg C].
        mbtd_deg:
          type:
          - number
          - 'null'
          format: double
          description: Spark retard from MBT timing [deg] (0 = at MBT).
          maximum: 20
          minimum: -10
        motored_pressure_trace:
          oneOf:
          - type: 'null'
          - $ref: '#/components/schemas/TraceInput'
            description: |-
              The motored trace that goes with a measured `pressure_trace` (for the mass
              fraction burnt; the built-in model makes its own).
        oil:
          oneOf:
          - type: 'null'
          - $ref: '#/components/schemas/OilInput'
            description: Lubricant.
        oil_supply_um:
          type:
          - number
          - 'null'
          format: double
          description: Oil film on the liner ahead of the ring [um]; absent = fully flooded.
          maximum: 1000
          minimum: 0.01
        peak_pressure_bar:
          type:
          - number
          - 'null'
          format: double
          description: 'Built-in model: peak fired pressure [bar].'
          maximum: 400
          minimum: 2
        piston_temperature_c:
          type:
          - number
          - 'null'
          format: double
          description: Piston temperature, the temperature of the gas in the ring pack [deg C].
          maximum: 600
          minimum: -40
        pressure_trace:
          oneOf:
          - type: 'null'
          - $ref: '#/components/schemas/TraceInput'
            description: Measured cylinder pressure; replaces the built-in model.
        residual_gas_fraction:
          type:
          - number
          - 'null'
          format: double
          description: Residual gas fraction of the charge [-].
          maximum: 0.3
          minimum: 0
        ring_temperature_c:
          type:
          - number
          - 'null'
          format: double
          description: Running temperature of the top ring, for its thermal gap closure [deg C].
          maximum: 500
          minimum: -40
        speed_rpm:
          type:
          - number
          - 'null'
          format: double
          description: Engine speed [rpm].
          maximum: 12000
          minimum: 10
      additionalProperties: false
    OperatingPreset:
      type: object
      description: The default operating point of a preset.
      required:
      - speed_rpm
      - oil
      - liner_temperature_top_c
      - liner_temperature_bottom_c
      - below_ring_pressure_fraction
      - crankcase_pressure_bar
      properties:
        below_ring_pressure_fraction:
          type: number
          format: double
          description: 'Uncoupled gas rule: below-ring pressure fraction [-].'
        crankcase_pressure_bar:
          type: number
          format: double
          description: |-
            Crankcase pressure [bar]; of a two-stroke crosshead engine the scavenge
            space below the piston, whose pressure the request's intake pressure
            sets (this field then equals the preset's intake pressure).
        liner_temperature_bottom_c:
          type: number
          format: double
          description: See `liner_temperature_top_c`.
        liner_temperature_top_c:
          type: number
          format: double
          description: |-
            Liner temperature at the ring's TDC and BDC positions [deg C] (linear along
            the stroke).
        oil:
          $ref: '#/components/schemas/OilPreset'
          description: Oil.
        speed_rpm:
          type: number
          format: double
          description: Engine speed [rpm].
    OptimisationRequest:
      type: object
      description: The request of `ringpack optimise`.
      required:
      - variables
      properties:
        constraints:
          type: array
          items:
            $ref: '#/components/schemas/Constraint'
          description: Constraints on summary fields.
        design:
          oneOf:
          - type: 'null'
          - $ref: '#/components/schemas/DesignInput'
            description: The start, and the values of the fixed fields.
        max_evaluations:
          type:
          - integer
          - 'null'
          description: |-
            Evaluation budget (default 400; 10 to 100000, and at least what the
            method's first step takes: 1 + 2n for an SQP run in n variables, that
            per point and end of an SQP front, 40 for NSGA-II). No method evaluates
            beyond it; a run it stops says so in its status.
          maximum: 100000
          minimum: 10
        method:
          oneOf:
          - type: 'null'
          - $ref: '#/components/schemas/Method'
            description: '`sqp` (default).'
        objective:
          oneOf:
          - type: 'null'
          - $ref: '#/components/schemas/SummaryField'
            description: |-
              Summary field to minimise (default `total_loss_power_w`; with `pareto`,
              unused).
        operating:
          oneOf:
          - type: 'null'
          - $ref: '#/components/schemas/OperatingInput'
            description: One operating point (as in an evaluation request).
        operating_points:
          type:
          - array
          - 'null'
          items:
            type: object
          description: Several (1 to 20), each with a `weight` (default 1).
          maxItems: 20
          minItems: 1
        pareto:
          oneOf:
          - type: 'null'
          - $ref: '#/components/schemas/ParetoRequest'
            description: A front of two objectives instead of one optimum.
        preset:
          type:
          - string
          - 'null'
          description: Preset (default `turnbull2021-si`).
          enum:
          - turnbull2021-si
          - diesel-95x117
          - wolff-marine-2s
          - null
        seed:
          type:
          - integer
          - 'null'
          description: Seed of the stochastic methods (the SQP does not use it).
          maximum: 18446744073709551615
          minimum: 0
        solver:
          oneOf:
          - type: 'null'
          - $ref: '#/components/schemas/SolverInput'
            description: Solver settings of every evaluation.
        variables:
          type: object
          description: 'The variables: design fields with optional bounds.'
          additionalProperties:
            $ref: '#/components/schemas/Bounds'
          propertyNames:
            type: string
            enum:
            - barrel_offset_um
            - axial_height_mm
            - tension_n
            - end_gap_mm
            - crown_height_um
            - second_ring_tension_n
            - second_ring_hot_gap_mm
            - oil_ring_tension_n
            - oil_ring_hot_gap_mm
          minProperties: 1
      additionalProperties: false
    OptimisationResult:
      type: object
      description: The result of `ringpack optimise`.
      required:
      - status
      - pareto
      - history
      - evaluations
      - failed_evaluations
      - iterations
      - bounds
      properties:
        best:
          oneOf:
          - type: 'null'
          - $ref: '#/components/schemas/DesignResult'
            description: The best design.
        bounds:
          type: object
          description: The variables' bounds used (butting raises the end gap's).
          additionalProperties:
            type: array
            items:
              type: number
              format: double
          propertyNames:
            type: string
        evaluations:
          type: integer
          description: |-
            Ring evaluations (cached repeats not counted; a resumed run's include
            those before it was stopped) and iterations.
          minimum: 0
        failed_evaluations:
          type: integer
          description: |-
            Of `evaluations`, those that failed (refused by the solver at that
            design, not valid, or a figure the run needs null or not finite): never
            used as values, never the best design or a front member.
          minimum: 0
        history:
          type: array
          items:
            $ref: '#/components/schemas/HistoryEntry'
          description: The course of the run (of each front point's run, one after another).
        hypervolume:
          oneOf:
          - type: 'null'
          - $ref: '#/components/schemas/Hypervolume'
            description: 'With `pareto`: the front''s hypervolume and its reference point.'
        iterations:
          type: integer
          format: int64
          minimum: 0
        kkt_residual:
          type:
          - number
          - 'null'
          format: double
          description: KKT residual at the best design.
        pareto:
          type: array
          items:
            $ref: '#/components/schemas/DesignResult'
          description: The front, with `pareto`.
        status:
          type: string
          description: '`converged`, or why the run stopped.'
    PackPreset:
      type: object
      description: |-
        The ring pack around the top ring, for the gas-flow model (boundary units; see
        [`crate::gas::pack`]). The second ring and the oil ring are pack data; the top
        ring's section and gap come from the design.
      required:
      - land_height_mm
      - land_clearance_mm
      - groove_back_depth_mm
      - side_clearance_um
      - second_ring_axial_height_mm
      - second_ring_radial_width_mm
      - second_ring_hot_gap_mm
      - second_ring_tension_n
      - second_ring_face
      - oil_ring_hot_gap_mm
      - lower_rings
      - discharge_coefficient
      - piston_temperature_c
      - top_ring_temperature_c
      - ring_expansion_per_k
      - liner_expansion_per_k
      - flank_wetted_fraction
      - seated_flank_gap_um
      - flank_contact_gap_um
      properties:
        discharge_coefficient:
          type: number
          format: double
          description: Discharge coefficient of every orifice [-].
        flank_contact_gap_um:
          type: number
          format: double
          description: Clearance at which the ring touches a flank (the flanks' roughness) [um].
        flank_wetted_fraction:
          type: number
          format: double
          description: |-
            Share of the top ring's radial width over which its flank clearances hold
            oil (squeeze damping of the lift) [-].
        groove_back_depth_mm:
          type: array
          items:
            type: number
            format: double
          description: Radial depth of the groove space behind the top and the second ring [mm].
        land_clearance_mm:
          type: array
          items:
            type: number
            format: double
          description: |-
            Radial piston-to-liner clearance of the top, second and third lands, hot
            [mm].
        land_height_mm:
          type: array
          items:
            type: number
            format: double
          description: Axial heights of the top, second and third lands [mm].
        liner_expansion_per_k:
          type: number
          format: double
          description: Thermal expansion coefficient of the liner [1/K].
        lower_rings:
          $ref: '#/components/schemas/LowerRingsPreset'
          description: 'The rings below the second: an oil control ring, or compression rings.'
        oil_ring_hot_gap_mm:
          type: number
          format: double
          description: |-
            Oil ring (or the rings below the second, lumped): end gap in the running
            engine [mm].
        piston_temperature_c:
          type: number
          format: double
          description: Piston temperature, the temperature of the gas in the crevices [C].
        ring_expansion_per_k:
          type: number
          format: double
          description: Thermal expansion coefficient of the top ring [1/K].
        seated_flank_gap_um:
          type: number
          format: double
          description: |-
            Leakage gap of a flank the ring sits on: the effective height of the flow
            path through the contact [um].
        second_ring_axial_height_mm:
          type: number
          format: double
          description: 'Second ring: axial height [mm].'
        second_ring_face:
          $ref: '#/components/schemas/FacePreset'
          description: |-
            Second ring: the face, a barrel (a taper-faced ring as a barrel whose apex
            sits near the lower edge).
        second_ring_hot_gap_mm:
          type: number
          format: double
          description: 'Second ring: end gap in the running engine [mm].'
        second_ring_radial_width_mm:
          type: number
          format: double
          description: 'Second ring: radial width [mm].'
        second_ring_tension_n:
          type: number
          format: double
          description: 'Second ring: tangential tension [N].'
        side_clearance_um:
          type: array
          items:
            type: number
            format: double
          description: Axial side clearance of the top and the second ring in their grooves [um].
        top_ring_temperature_c:
          type: number
          format: double
          description: Running temperature of the top ring, for its thermal gap closure [C].
    PackRingOut:
      type: object
      description: One ring below the top ring over the cycle.
      required:
      - ring
      - fmep_kpa
      - friction_power_w
      - min_film_um
      - min_film_crank_deg
      - peak_friction_n
      - peak_friction_crank_deg
      - boundary_friction_share
      - failed_steps
      - fallback_steps
      - collapsed_share
      - oil_left_above_mg_per_cycle
      properties:
        boundary_friction_share:
          type: number
          format: double
          description: Boundary share of its friction work [-].
        collapsed_share:
          type: number
          format: double
          description: |-
            Share of the cycle at which a face of the ring is collapsed: pushed off
            the liner by the gas around it (reverse flow), that face without film
            or friction [-].
        failed_steps:
          type: integer
          description: Steps at which a face's film did not converge (last cycle).
          minimum: 0
        fallback_steps:
          type: integer
          description: Steps that needed the bracketed fallback (last cycle).
          minimum: 0
        fmep_kpa:
          type: number
          format: double
          description: Friction work per cycle over one cylinder's swept volume [kPa].
        friction_power_w:
          type: number
          format: double
          description: Cycle-mean friction power [W].
        min_film_crank_deg:
          type: number
          format: double
          description: Where [deg].
        min_film_um:
          type: number
          format: double
          description: Smallest minimum film of its faces [um].
        oil_left_above_mg_per_cycle:
          type: number
          format: double
          description: |-
            Oil its uppermost face left on the liner above the ring on the
            downstrokes: the oil it lets up the liner [mg per cycle].
        peak_friction_crank_deg:
          type: number
          format: double
          description: Where [deg].
        peak_friction_n:
          type: number
          format: double
          description: Largest |friction| of the ring [N].
        ring:
          type: string
          description: '`second`, `oil`, `third` or `fourth`.'
    PackRingTraceOut:
      type: object
      description: One ring below the top ring, per crank step (the steps of `traces`).
      required:
      - ring
      - friction_n
      - friction_power_w
      - min_film_um
      - above_pressure_bar
      - back_pressure_bar
      - below_pressure_bar
      properties:
        above_pressure_bar:
          type: array
          items:
            type: number
            format: double
          description: Above the ring (the land above it) [bar].
        back_pressure_bar:
          type: array
          items:
            type: number
            format: double
          description: Behind the ring (its groove) [bar].
        below_pressure_bar:
          type: array
          items:
            type: number
            format: double
          description: Below the ring [bar].
        friction_n:
          type: array
          items:
            type: number
            format: double
          description: Friction on the ring (its faces together), + toward the head [N].
        friction_power_w:
          type: array
          items:
            type: number
            format: double
          description: '[W]'
        min_film_um:
          type: array
          items:
            type: number
            format: double
          description: Smallest minimum film of its faces [um].
        ring:
          type: string
          description: '`second`, `oil`, `third` or `fourth`.'
    ParetoRequest:
      type: object
      description: A two-objective front.
      required:
      - objectives
      - points
      properties:
        objectives:
          type: array
          items:
            $ref: '#/components/schemas/SummaryField'
          description: The two summary fields, both minimised.
          maxItems: 2
          minItems: 2
        points:
          type: integer
          description: |-
            Points of the front (2 to 50; the epsilon-constraint sweep's
            levels).
          maximum: 50
          minimum: 2
        reference:
          type:
          - array
          - 'null'
          items:
            type: number
            format: double
          description: |-
            Reference point of the hypervolume (default: 5 % beyond the front's worst
            value of each objective).
          maxItems: 2
          minItems: 2
      additionalProperties: false
    Preset:
      type: object
      description: One built-in engine.
      required:
      - name
      - description
      - source
      - bore_mm
      - crank_radius_mm
      - rod_length_mm
      - strokes
      - ring_radial_thickness_mm
      - ring_density_kg_m3
      - surfaces
      - combustion
      - design
      - operating
      - pack
      - default_axial_nodes
      - notes
      properties:
        bore_mm:
          type: number
          format: double
          description: Bore [mm].
        cda:
          oneOf:
          - type: 'null'
          - $ref: '#/components/schemas/CdaPreset'
            description: 'The engine''s cylinders and its cylinder-deactivation mode (`None`: no CDA).'
        combustion:
          $ref: '#/components/schemas/CombustionPreset'
          description: Cylinder pressure model.
        crank_radius_mm:
          type: number
          format: double
          description: Crank radius [mm].
        default_axial_nodes:
          type: integer
          description: |-
            Default nodes across the ring face (the resolution at which halving the
            crank step and doubling the nodes moves FMEP and the minimum film by under
            1 %, docs/validation.md section 1).
          minimum: 0
        description:
          type: string
          description: One line.
        design:
          $ref: '#/components/schemas/DesignPreset'
          description: Default design.
        name:
          type: string
          description: Name used in requests.
        notes:
          type: array
          items:
            type: string
          description: Every modelling choice the seeds do not fix.
        operating:
          $ref: '#/components/schemas/OperatingPreset'
          description: Default operating point.
        pack:
          $ref: '#/components/schemas/PackPreset'
          description: The ring pack for the gas-flow model.
        ring_density_kg_m3:
          type: number
          format: double
          description: Ring material density [kg/m^3].
        ring_radial_thickness_mm:
          type: number
          format: double
          description: Ring radial thickness [mm].
        rod_length_mm:
          type: number
          format: double
          description: Connecting rod length [mm].
        scavenge_ports:
          oneOf:
          - type: 'null'
          - $ref: '#/components/schemas/ScavengePortsPreset'
            description: 'The liner''s scavenge ports (`None`: a four-stroke, no ports).'
        source:
          type: string
          description: Seed and table the data come from.
        spark_ignition:
          oneOf:
          - type: 'null'
          - $ref: '#/components/schemas/SparkIgnitionPreset'
            description: |-
              Mixture and fuel of a spark-ignition engine, for the emission indices
              (`None`: compression ignition, to which the Shayler correlations do not
              apply).
        strokes:
          type: integer
          format: int32
          description: 4 or 2.
          minimum: 0
        surfaces:
          $ref: '#/components/schemas/SurfacePreset'
          description: Surfaces.
    Problem:
      type: object
      required:
      - type
      - title
      - status
      - detail
      properties:
        allowed:
          description: The allowed range or set
        detail:
          type: string
        field:
          type: string
          description: JSON path of the offending input
        status:
          type: integer
        title:
          type: string
        type:
          type: string
          description: /problems/<kind>
        value:
          description: The offending value, when there is one
    ResolvedDesign:
      type: object
      description: The design as resolved (request over preset), boundary units.
      required:
      - barrel_offset_um
      - axial_height_mm
      - tension_n
      - end_gap_mm
      - crown_height_um
      - second_ring_tension_n
      - second_ring_hot_gap_mm
      - oil_ring_tension_n
      - oil_ring_hot_gap_mm
      properties:
        axial_height_mm:
          type: number
          format: double
          description: Axial height [mm].
        barrel_offset_um:
          type: number
          format: double
          description: Barrel apex offset from the face centre [um], + toward the chamber.
        crown_height_um:
          type: number
          format: double
          description: Crown height [um].
        end_gap_mm:
          type: number
          format: double
          description: |-
            Cold end gap [mm] (the gap as cut and measured in the ring's check gauge;
            the running gap is `summary.hot_end_gap_mm`).
        oil_ring_hot_gap_mm:
          type: number
          format: double
          description: |-
            Oil ring: end gap in the running engine [mm] (the marine engine: the gas
            model's one orifice for rings 3 and 4).
        oil_ring_tension_n:
          type: number
          format: double
          description: |-
            Oil ring: tangential tension of ring and expander [N] (the marine
            engine: of rings 3 and 4, each).
        second_ring_hot_gap_mm:
          type: number
          format: double
          description: 'Second ring: end gap in the running engine [mm].'
        second_ring_tension_n:
          type: number
          format: double
          description: 'Second ring: tangential tension [N].'
        tension_n:
          type: number
          format: double
          description: Tangential tension [N].
    ScavengePortsPreset:
      type: object
      description: |-
        The scavenge ports of a two-stroke liner (docs/model.md §12). Their upper
        edge is where the crown uncovers them at port opening (the cylinder
        pressure model's, 360 deg - IVC), their lower edge where the crown is at
        BDC (the ports fully open there, as the pressure model has them).
      required:
      - open_fraction
      properties:
        open_fraction:
          type: number
          format: double
          description: |-
            Share of the bore's circumference open between the bars of the ports
            [-].
    SnapshotOut:
      type: object
      description: The film around the ring at one crank angle.
      required:
      - requested_deg
      - crank_deg
      - back_pressure_bar
      - min_film_um
      - ring_bore_gap_um
      - film_load_n_per_m
      - asperity_load_n_per_m
      - friction_n_per_m
      properties:
        asperity_load_n_per_m:
          type: array
          items:
            type: number
            format: double
          description: Asperity load at each station [N/m].
        back_pressure_bar:
          type: number
          format: double
          description: Pressure behind the ring [bar].
        crank_deg:
          type: number
          format: double
          description: The crank-grid node it fell on [deg].
        film_load_n_per_m:
          type: array
          items:
            type: number
            format: double
          description: Film load at each station [N/m].
        friction_n_per_m:
          type: array
          items:
            type: number
            format: double
          description: Friction at each station [N/m], + toward the head.
        min_film_um:
          type: array
          items:
            type: number
            format: double
          description: Minimum film at each station [um].
        requested_deg:
          type: number
          format: double
          description: The crank angle asked for [deg].
        ring_bore_gap_um:
          type: array
          items:
            type: number
            format: double
          description: Ring-bore gap at each station [um].
    SolverInput:
      type: object
      description: Solver settings, boundary units.
      properties:
        asperity_model:
          oneOf:
          - type: 'null'
          - $ref: '#/components/schemas/AsperityInput'
            description: '`exact` (default), `polynomial`, `power_law`.'
        axial_nodes:
          type:
          - integer
          - 'null'
          description: Nodes across the ring face.
          maximum: 2001
          minimum: 11
        cavitation:
          oneOf:
          - type: 'null'
          - $ref: '#/components/schemas/CavitationInput'
            description: '`jfo` (default), `reynolds`, `half_sommerfeld`, `open`.'
        cavitation_pressure_kpa:
          type:
          - number
          - 'null'
          format: double
          description: |-
            A fixed cavitation pressure [kPa, absolute], in place of the gas-aware
            cavity (a closed cavity at atmospheric pressure, one open to a ring edge
            at that edge's gas pressure).
          maximum: 500
          minimum: 0
        circumferential_nodes:
          type:
          - integer
          - 'null'
          description: '`2d`: film stations around the ring.'
          maximum: 96
          minimum: 8
        crank_step_deg:
          type:
          - number
          - 'null'
          format: double
          description: Crank step at the dead centres [deg].
          maximum: 5
          minimum: 0.05
        fidelity:
          oneOf:
          - type: 'null'
          - $ref: '#/components/schemas/FidelityInput'
            description: |-
              `1d` (default: an axisymmetric film) or `2d` (the film at stations around
              the ring, the ring bent by the bore it sits in).
        film_2d_crank_deg:
          type:
          - array
          - 'null'
          items:
            type: number
            format: double
          description: '`2d`: crank angles [deg] at which the circumferential film is reported.'
        gas_model:
          oneOf:
          - type: 'null'
          - $ref: '#/components/schemas/GasModelInput'
            description: |-
              `coupled` (default: the ring-pack gas-flow model) or `uncoupled` (the
              pressure rule without gas flow).
        gas_substep_deg:
          type:
          - number
          - 'null'
          format: double
          description: Largest sub-step of the gas model [deg].
          maximum: 2
          minimum: 0.01
        max_crank_step_deg:
          type:
          - number
          - 'null'
          format: double
          description: |-
            Crank step at mid-stroke [deg] (the grid is fine at the dead centres and
            coarse at mid-stroke); default [`DEFAULT_MID_STROKE_STEP_RATIO`] times
            `crank_step_deg`; equal to it for a uniform grid.
          maximum: 20
          minimum: 0.05
        max_cycles:
          type:
          - integer
          - 'null'
          description: Cycles allowed to reach periodicity (default [`DEFAULT_MAX_CYCLES`]).
          maximum: 50
          minimum: 2
        periodic_tolerance:
          type:
          - number
          - 'null'
          format: double
          description: Periodicity tolerance (relative).
          maximum: 0.1
          minimum: 1e-9
      additionalProperties: false
    SparkIgnitionPreset:
      type: object
      description: Mixture, timing and fuel of a spark-ignition preset (boundary units).
      required:
      - afr_stoich
      - afr
      - mbtd_deg
      - egr_percent
      - residual_gas_fraction
      properties:
        afr:
          type: number
          format: double
          description: Air-fuel ratio [-].
        afr_stoich:
          type: number
          format: double
          description: Stoichiometric air-fuel ratio of the fuel [-].
        egr_percent:
          type: number
          format: double
          description: Exhaust gas recirculation [% of the charge mass].
        mbtd_deg:
          type: number
          format: double
          description: Spark retard from MBT timing [deg].
        residual_gas_fraction:
          type: number
          format: double
          description: Residual gas fraction of the charge at this operating point [-].
    SummaryField:
      type: string
      description: |-
        A figure of [`SummaryOut`], by name: what an optimiser's objective and
        constraints, and a sensitivity's outputs, name (serde: the field's name).
      enum:
      - fmep_kpa
      - friction_power_w
      - friction_work_j_per_cycle
      - min_film_um
      - min_film_crank_deg
      - min_lambda
      - max_asperity_pressure_mpa
      - boundary_friction_share
      - peak_friction_n
      - peak_friction_crank_deg
      - mid_stroke_film_um
      - max_film_pressure_bar
      - hot_end_gap_mm
      - blowby_mg_per_cycle
      - port_outflow_mg_per_cycle
      - blowby_l_per_min
      - gas_leakage_power_w
      - total_loss_power_w
      - max_ring_lift_um
      - ring_lifted_share
      - ring_collapsed_share
      - max_collapse_gap_um
      - ei_co_g_per_kg
      - ei_hc_g_per_kg
      - ei_nox_g_per_kg
      - ring_co_g_per_h
      - ring_hc_g_per_h
      - ring_nox_g_per_h
      - crevice_unburnt_mg_per_cycle
      - pack_fmep_kpa
      - pack_friction_power_w
      - second_ring_fmep_kpa
      - second_ring_friction_power_w
      - second_ring_min_film_um
      - oil_ring_fmep_kpa
      - oil_ring_friction_power_w
      - oil_ring_min_film_um
      - oil_evaporation_g_per_h
      - oil_past_top_ring_mg_per_cycle
      - oil_past_second_ring_mg_per_cycle
      - oil_past_oil_ring_mg_per_cycle
    SummaryOut:
      type: object
      description: Headline figures of the periodic cycle.
      required:
      - fmep_kpa
      - friction_power_w
      - friction_work_j_per_cycle
      - min_film_um
      - min_film_crank_deg
      - min_lambda
      - max_asperity_pressure_mpa
      - boundary_friction_share
      - peak_friction_n
      - peak_friction_crank_deg
      - mid_stroke_film_um
      - max_film_pressure_bar
      - hot_end_gap_mm
      - pack_fmep_kpa
      - pack_friction_power_w
      properties:
        blowby_l_per_min:
          type:
          - number
          - 'null'
          format: double
          description: |-
            Blow-by of this cylinder as a volume flow of gas at 101.325 kPa and 20 C
            [L/min].
        blowby_mg_per_cycle:
          type:
          - number
          - 'null'
          format: double
          description: |-
            Net gas mass into the crankcase per cycle [mg] (null with the uncoupled gas
            rule, as are the other gas figures): past the lowest ring, and on a
            two-stroke liner through the scavenge ports.
        boundary_friction_share:
          type: number
          format: double
          description: Boundary share of the friction work [-].
        crevice_unburnt_mg_per_cycle:
          type:
          - number
          - 'null'
          format: double
          description: |-
            Unburnt charge entering the top-ring crevice per cycle [mg] (seed 000 eq
            18).
        ei_co_g_per_kg:
          type:
          - number
          - 'null'
          format: double
          description: |-
            Engine-out emission index of CO [g per kg of fuel] (Shayler et al., seed 000
            eq 22; null for compression ignition, as are the other emission figures).
        ei_hc_g_per_kg:
          type:
          - number
          - 'null'
          format: double
          description: Engine-out emission index of HC [g/kg] (seed 000 eq 27).
        ei_nox_g_per_kg:
          type:
          - number
          - 'null'
          format: double
          description: Engine-out emission index of NOx [g/kg] (seed 000 eq 30, resolved).
        fmep_kpa:
          type: number
          format: double
          description: Ring friction work per cycle over one cylinder's swept volume [kPa].
        friction_power_w:
          type: number
          format: double
          description: Cycle-mean friction power [W].
        friction_work_j_per_cycle:
          type: number
          format: double
          description: Friction work per cycle [J].
        gas_leakage_power_w:
          type:
          - number
          - 'null'
          format: double
          description: |-
            Cycle-mean throttling power of the gas leaking past the top ring [W]
            (seed 000 eq 14).
        hot_end_gap_mm:
          type: number
          format: double
          description: |-
            End gap of the top ring in the running engine [mm] (the cold design gap
            less its thermal closure).
        max_asperity_pressure_mpa:
          type: number
          format: double
          description: Largest asperity pressure [MPa].
        max_collapse_gap_um:
          type:
          - number
          - 'null'
          format: double
          description: Largest gas gap between the collapsed ring's face and the liner [um].
        max_film_pressure_bar:
          type: number
          format: double
          description: Largest film pressure [bar].
        max_ring_lift_um:
          type:
          - number
          - 'null'
          format: double
          description: Largest lift of the top ring off its groove's lower flank [um].
        mid_stroke_film_um:
          type: number
          format: double
          description: Mean minimum film at the mid-strokes [um].
        min_film_crank_deg:
          type: number
          format: double
          description: Where [deg].
        min_film_um:
          type: number
          format: double
          description: Smallest minimum film [um].
        min_lambda:
          type: number
          format: double
          description: Smallest h_m / sigma [-].
        oil_evaporation_g_per_h:
          type:
          - number
          - 'null'
          format: double
          description: |-
            Oil evaporating from the liner into the chamber [g/h]: the part of the
            lube oil consumption that the oil the top ring leaves on the liner
            gives (seed 001 eq 26; `1d`, null in `2d`).
        oil_past_oil_ring_mg_per_cycle:
          type:
          - number
          - 'null'
          format: double
          description: |-
            Oil the oil ring (its upper land; the marine engine: ring 3) lets up
            the liner on its downstrokes: the oil it lets into the pack [mg per
            cycle].
        oil_past_second_ring_mg_per_cycle:
          type:
          - number
          - 'null'
          format: double
          description: Oil the second ring lets up the liner on its downstrokes [mg per cycle].
        oil_past_top_ring_mg_per_cycle:
          type:
          - number
          - 'null'
          format: double
          description: |-
            Oil the top ring leaves on the liner above itself on its downstrokes,
            carried up past it by the liner film [mg per cycle] (`1d`): the oil it
            meets again on its upstrokes, less what evaporates.
        oil_ring_fmep_kpa:
          type:
          - number
          - 'null'
          format: double
          description: |-
            The oil ring's friction work per cycle over the swept volume [kPa] (its
            two lands; the marine engine: rings 3 and 4 together).
        oil_ring_friction_power_w:
          type:
          - number
          - 'null'
          format: double
          description: |-
            The oil ring's cycle-mean friction power [W] (the marine engine: rings 3
            and 4).
        oil_ring_min_film_um:
          type:
          - number
          - 'null'
          format: double
          description: |-
            The oil ring's smallest minimum film, of either land [um] (the marine
            engine: of rings 3 and 4).
        pack_fmep_kpa:
          type: number
          format: double
          description: |-
            Friction work per cycle of the whole pack (top ring and every ring below
            it) over one cylinder's swept volume [kPa]; `fmep_kpa` is the top ring's.
        pack_friction_power_w:
          type: number
          format: double
          description: Cycle-mean friction power of the whole pack [W].
        peak_friction_crank_deg:
          type: number
          format: double
          description: Where [deg].
        peak_friction_n:
          type: number
          format: double
          description: Largest |friction| [N].
        port_outflow_mg_per_cycle:
          type:
          - number
          - 'null'
          format: double
          description: |-
            The part of the blow-by that the second and third lands vent through the
            scavenge ports as they pass them [mg per cycle] (null without ports).
        ring_co_g_per_h:
          type:
          - number
          - 'null'
          format: double
          description: |-
            CO from the fuel burnt to make good the ring's friction and leakage power
            [g/h].
        ring_collapsed_share:
          type:
          - number
          - 'null'
          format: double
          description: |-
            Share of the cycle the top ring spends radially collapsed (its face pushed
            off the liner by the gas, which then flows past the face) [-].
        ring_hc_g_per_h:
          type:
          - number
          - 'null'
          format: double
          description: |-
            HC from that fuel, plus the fuel of the unburnt charge entering the crevice
            [g/h].
        ring_lifted_share:
          type:
          - number
          - 'null'
          format: double
          description: Share of the cycle the top ring spends off its lower flank [-].
        ring_nox_g_per_h:
          type:
          - number
          - 'null'
          format: double
          description: NOx from that fuel [g/h].
        second_ring_fmep_kpa:
          type:
          - number
          - 'null'
          format: double
          description: The second ring's friction work per cycle over the swept volume [kPa].
        second_ring_friction_power_w:
          type:
          - number
          - 'null'
          format: double
          description: The second ring's cycle-mean friction power [W].
        second_ring_min_film_um:
          type:
          - number
          - 'null'
          format: double
          description: The second ring's smallest minimum film [um].
        total_loss_power_w:
          type:
          - number
          - 'null'
          format: double
          description: Friction power plus gas leakage power [W].
    SurfacePreset:
      type: object
      description: Surfaces of the ring-liner pair.
      required:
      - ring_roughness_um
      - liner_roughness_um
      - xi_kappa_sigma
      - sigma_over_kappa
      - ring_modulus_gpa
      - ring_poisson
      - liner_modulus_gpa
      - liner_poisson
      - boundary_shear_coefficient
      properties:
        boundary_shear_coefficient:
          type: number
          format: double
          description: Coefficient of boundary shear strength zeta [-].
        liner_modulus_gpa:
          type: number
          format: double
          description: Liner modulus [GPa].
        liner_poisson:
          type: number
          format: double
          description: Liner Poisson's ratio [-].
        liner_roughness_um:
          type: number
          format: double
          description: Liner rms roughness [um].
        ring_modulus_gpa:
          type: number
          format: double
          description: Ring modulus [GPa].
        ring_poisson:
          type: number
          format: double
          description: Ring Poisson's ratio [-].
        ring_roughness_um:
          type: number
          format: double
          description: Ring face rms roughness [um].
        sigma_over_kappa:
          type: number
          format: double
          description: sigma / kappa [-].
        xi_kappa_sigma:
          type: number
          format: double
          description: xi kappa sigma [-].
    TableLiner:
      type: object
      description: Tabulated liner temperature.
      required:
      - position_mm
      - temperature
      properties:
        position_mm:
          type: array
          items:
            type: number
            format: double
          description: Ring distance below its TDC position [mm], ascending.
        temperature:
          type: array
          items:
            type: number
            format: double
            maximum: 400
            minimum: -40
          description: Temperature [deg C].
      additionalProperties: false
    TraceInput:
      type: object
      description: A pressure trace in boundary units.
      required:
      - crank_deg
      - pressure_bar
      properties:
        crank_deg:
          type: array
          items:
            type: number
            format: double
          description: Crank angles [deg], ascending, within one cycle.
        pressure_bar:
          type: array
          items:
            type: number
            format: double
            maximum: 500
            minimum: 0.05
          description: Absolute pressures [bar].
      additionalProperties: false
    TracesOut:
      type: object
      description: Traces over the cycle at the crank step.
      required:
      - crank_deg
      - min_film_um
      - friction_n
      - viscous_friction_n
      - boundary_friction_n
      - friction_power_w
      - cylinder_pressure_bar
      - top_land_pressure_bar
      - back_pressure_bar
      - second_land_pressure_bar
      - blowby_mg_per_s
      - top_ring_leak_mg_per_s
      - ring_lift_um
      - collapse_gap_um
      - asperity_load_n
      - film_load_n
      - liner_temperature_c
      - piston_velocity_m_per_s
      properties:
        asperity_load_n:
          type: array
          items:
            type: number
            format: double
          description: '[N]'
        back_pressure_bar:
          type: array
          items:
            type: number
            format: double
          description: Behind the ring (the top groove) [bar].
        blowby_mg_per_s:
          type: array
          items:
            type: number
            format: double
          description: Gas flow into the crankcase [mg/s] (zero with the uncoupled rule).
        boundary_friction_n:
          type: array
          items:
            type: number
            format: double
          description: '[N]'
        collapse_gap_um:
          type: array
          items:
            type: number
            format: double
          description: |-
            Gas gap between the face of the collapsed top ring and the liner [um] (0
            while the film carries the ring).
        crank_deg:
          type: array
          items:
            type: number
            format: double
          description: '[deg]'
        cylinder_pressure_bar:
          type: array
          items:
            type: number
            format: double
          description: '[bar]'
        film_load_n:
          type: array
          items:
            type: number
            format: double
          description: '[N]'
        friction_n:
          type: array
          items:
            type: number
            format: double
          description: Total friction on the ring, + toward the head [N].
        friction_power_w:
          type: array
          items:
            type: number
            format: double
          description: '[W]'
        liner_temperature_c:
          type: array
          items:
            type: number
            format: double
          description: '[C]'
        min_film_um:
          type: array
          items:
            type: number
            format: double
          description: '[um]'
        oil_evaporation_mg_per_s:
          type:
          - array
          - 'null'
          items:
            type: number
            format: double
          description: Oil evaporating from the liner [mg/s] (`1d`).
        pack:
          type: array
          items:
            $ref: '#/components/schemas/PackRingTraceOut'
          description: |-
            Each ring below the top ring: its friction, film and the pressures
            around it.
        piston_velocity_m_per_s:
          type: array
          items:
            type: number
            format: double
          description: Piston velocity, + toward the head [m/s].
        ring_lift_um:
          type: array
          items:
            type: number
            format: double
          description: Lift of the top ring off its groove's lower flank [um].
        second_land_pressure_bar:
          type: array
          items:
            type: number
            format: double
          description: Below the ring (the second land) [bar].
        top_land_pressure_bar:
          type: array
          items:
            type: number
            format: double
          description: Above the ring (the top land) [bar].
        top_ring_leak_mg_per_s:
          type: array
          items:
            type: number
            format: double
          description: |-
            Gas flow past the top ring (end gap, groove, and the face while the ring
            is collapsed), + toward the crankcase [mg/s].
        viscous_friction_n:
          type: array
          items:
            type: number
            format: double
          description: '[N]'
  responses:
    Busy:
      description: Every worker is busy, or the store is (a lock held past its timeout, failed I/O) and nothing was kept; retry after the given seconds.
      headers:
        Retry-After:
          schema:
            type: integer
      content:
        application/problem+json:
          schema:
            $ref: '#/components/schemas/Problem'
    Cancelled:
      description: The optimisation was cancelled (DELETE); the problem's `job` carries its id, status, last progress and times.
      content:
        application/problem+json:
          schema:
            allOf:
            - $ref: '#/components/schemas/Problem'
            - type: object
              required:
              - job
              properties:
                job:
                  type: object
                  required:
                  - id
                  - status
                  properties:
                    created_at:
                      type: string
                      format: date-time
                    id:
                      type: string
                    progress:
                      description: The last progress event
                    status:
                      type: string
                      enum:
                      - cancelled
                    updated_at:
                      type: string
                      format: date-time
    Problem:
      description: An RFC 9457 problem.
      content:
        application/problem+json:
          schema:
            $ref: '#/components/schemas/Problem'
    StoreFull:
      description: '507: the store''s filesystem is full and nothing was kept (no evaluation is answered that is not stored); retry after the given seconds.'
      headers:
        Retry-After:
          schema:
            type: integer
      content:
        application/problem+json:
          schema:
            $ref: '#/components/schemas/Problem'
  securitySchemes:
    bearer:
      type: http
      scheme: bearer
      description: Required on every route but /healthz when the service runs with RINGPACK_API_TOKENS.
security:
- {}
- bearer: []
