# yaml-language-server: $schema=scenario.schema.json
# Thesis sections 6.2-6.3 (Fig. 6.3, snapshots as Fig. 6.8): two planar mobile manipulators carry a beam, the
# leader driving straight while its end effector traces a sinusoid across the path, the follower complying with
# what its wrist sensor feels (no communication), splitting its motion between arm and base by mu = w / w_max.
# The thesis gives no object, speeds, amplitudes or gains for these runs: every such number is the lab's choice.
kind: pair_transport
title: "Leader and follower carry a beam (thesis 6.3): straight path, sinusoid, the split"
description: >-
  The leader drives at 5 cm/s while its end effector sways 5 cm across the path every 20 s; the follower
  turns the change in its wrist force into an end-effector velocity and shares it between arm and base.
robot:
  preset: planar-thesis
object:
  length: {value: 1.0, source: assumed, why: "the thesis gives its object only as a drawing; 1 m, which both arms reach at the start (mmlab.params.beam_params)"}
  width: {value: 0.05, source: assumed, why: "not given; a 5 cm bar (mmlab.params.beam_params)"}
  mass: {value: 2.0, source: assumed, why: "not given; 2 kg (mmlab.params.beam_params); in the plane its weight is borne vertically and does not enter"}
  grasp_margin: {value: 0.1, source: assumed, why: "not given; each end effector holds the beam 0.1 m in from its end (mmlab.params.beam_params)"}
initial:
  beam:
    x: {value: 0.0, source: assumed, why: "a lab choice: the beam starts at the origin"}
    y: {value: 0.0, source: assumed, why: "a lab choice: the beam starts at the origin"}
    phi: {value: 0.0, source: assumed, why: "a lab choice: the beam along world x, carried broadside along +y"}
  arm_base_distance: {value: 0.3, source: assumed, why: "a lab choice: the arm bases 0.3 m behind the beam, the elbows bent near a right angle (mu about 0.97)"}
  arm_base_spacing: {value: 0.6, source: assumed, why: "a lab choice: the bases 0.6 m apart, clear of each other (each 0.3 m wide)"}
leader:
  speed: {value: 0.05, source: assumed, why: "the thesis gives no speed; 5 cm/s, 2.5 m in 50 s"}
  amplitude: {value: 0.05, source: assumed, why: "the thesis gives no amplitude; 5 cm, an eighth of the arm's reach"}
  frequency: {value: 0.05, source: assumed, why: "the thesis gives no frequency; one sway per 20 s, two and a half over the run (measured: at 0.1 Hz the leader's end-effector error doubles)"}
  turn_rate: {value: 0.0, source: assumed, why: "the default run is straight (thesis 6.3); pair_transport_turn.yaml turns"}
  turn_start: {value: 20.0, source: assumed, why: "a lab choice; used only when turn_rate is not 0"}
  gains:
    K1: {value: 2.0, source: assumed, why: "not in the thesis; a lab choice for Kanayama's law (eq. 7.7) at 5 cm/s"}
    K2: {value: 100.0, source: assumed, why: "not in the thesis; K2 v_r = 5 1/(m s) at 5 cm/s: the follower's drag turns the leader otherwise (measured: K2 = 10 lets its heading drift by 0.45 rad)"}
    K3: {value: 20.0, source: assumed, why: "not in the thesis; K3 v_r = 1 1/s at 5 cm/s"}
  ee_gain: {value: 10.0, source: assumed, why: "not in the thesis; K_p of the leader arm's position correction (measured: 5 doubles its error, 20 saturates the joints)"}
  damping: {value: 0.01, source: assumed, why: "not in the thesis; the damped inverse's mu_d, as the single robot's (chapter 7)"}
follower:
  force_gain: {value: 0.003, source: assumed, why: "not in the thesis; K_F, inside the sampled loop's quasi-static bound rho(K D_ee) < 1 (measured: runs go unstable between 0.03 and 0.05 m/(N s))"}
  moment_gain: {value: 0.05, source: assumed, why: "not in the thesis; K_M, inside the quasi-static bound (measured: runs go unstable between 0.4 and 0.8 rad/(N m s))"}
  redundancy: split
  damping: {value: 0.01, source: assumed, why: "not in the thesis; the damped inverse's mu_d"}
  posture_gain: {value: 0.5, source: assumed, why: "a departure from the thesis (whose law has none): without it the follower's arm stretches under the steady pull; 0.5 1/s keeps mu above 0.7 (measured)"}
servo:
  leader:
    D_v: {value: 1000.0, source: assumed, why: "not in the thesis (its velocity loop is chapter 7's); a stiff servo, so the leader tracks against the follower's drag (measured: shared soft servos leave 8 cm of end-effector error)"}
    D_omega: {value: 100.0, source: assumed, why: "not in the thesis; a stiff servo, 0.1 of D_v times the base's 0.3 m width squared"}
    D_q: {value: 20.0, source: assumed, why: "not in the thesis; stiff, with dt Mbar^-1 D below 2 at the 5 ms step"}
  follower:
    D_v: {value: 100.0, source: assumed, why: "not in the thesis; a soft servo: the follower's resistance to being carried along is its damping D_ee (the admittance can at most halve it, see the preflight warning)"}
    D_omega: {value: 10.0, source: assumed, why: "not in the thesis; soft, as D_v"}
    D_q: {value: 1.0, source: assumed, why: "not in the thesis; soft, as D_v"}
  torque_limit:
    tracks: {value: 20.0, source: assumed, why: "the thesis gives no actuator limits; as in the single robot's runs"}
    joints: {value: 30.0, source: assumed, why: "the thesis gives no actuator limits; as in the single robot's runs"}
simulation:
  duration: {value: 50.0, source: thesis, ref: "Fig. 6.8 (snapshots up to 50 s)"}
  dt: {value: 0.005, source: assumed, why: "a lab choice: the engines' 200 Hz step, one sensor sample and one command"}
  engine: pymunk
  compare_engine: lab
  substeps: {value: 5, source: assumed, why: "a lab choice: 1 ms pymunk steps (mmlab.sim.pymunk_world)"}
  drop_force: {value: 100.0, source: assumed, why: "not in the thesis; what a small gripper holds before the beam slips (about 10 kg-force)"}
  live:
    dt: {value: 0.01, source: assumed, why: "measured (bench/pair_transport.py): the largest step at which the default run's servos stay stable; at 12.5 ms the beam drops after about 15 s, at 15 ms the leader's servo loop gain dt W D reaches 2.04 (warned), at 20 ms 2.73 (the beam drops at 0.12 s); the lab engine's only: pymunk at 10 ms drops the beam at 0.12 s"}
    duration: {value: 20.0, source: assumed, why: "measured: the live re-run at 10 ms costs about 60 ms of Python per simulated second in the bundled runtime (Pyodide 0.17.1), so 20 s (past the 13 s snapshot) keeps it near 1.5 s; the whole 50 s would take 3.3 s"}
    engine: lab
    note: "measured on pair_transport.yaml over its first 20 s, the 10 ms step moves the beam's path by at most 0.079 mm and the follower's |dF| by 0.064 N RMS against the 5 ms step (both in the lab engine)"
  snapshots:
    first: {value: 0.0, source: thesis, ref: "Fig. 6.8 (0 s)"}
    second: {value: 13.0, source: thesis, ref: "Fig. 6.8 (13 s)"}
    third: {value: 50.0, source: thesis, ref: "Fig. 6.8 (50 s)"}
