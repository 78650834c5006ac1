#!/usr/bin/env python3
"""Writes the seed corpora of the fuzz harnesses (tests/fuzz/corpus/<harness>/): the bundled job
specs, small synthetic inputs in each reader's format, and (given a built mcbench) a models file
and a result the project makes itself. Never copies of the recorded data.
  tests/fuzz/make_corpus.py [build/release/mcbench]
"""
import glob, json, os, subprocess, sys, tempfile

here = os.path.dirname(os.path.abspath(__file__))
repo = os.path.dirname(os.path.dirname(here))
corpus = os.path.join(here, 'corpus')


def put(harness, name, data):
    d = os.path.join(corpus, harness)
    os.makedirs(d, exist_ok=True)
    with open(os.path.join(d, name), 'wb') as f:
        f.write(data.encode() if isinstance(data, str) else data)


# spec_planning: the bundled job specs, and one small spec per feature.
for f in sorted(glob.glob(os.path.join(repo, 'scenarios', 'jobs', '*.json'))):
    put('spec_planning', os.path.basename(f), open(f).read())
specs = {
    'rail-sim-sweep-grid.json': {"version": 1, "scenario": "rail-sim", "filter": {"type": "ekf"}, "trials": 2, "seed": 3,
                                 "sweep": {"method": "grid", "parameters": {"filter.sigma_scale": {"values": [0.5, 1, 2]},
                                                                            "filter.fusion": {"values": ["sequential", "blue"]}}}},
    'rail-list.json': {"version": 1, "scenario": "rail-training1", "filter": {"type": "ekf"},
                       "sweep": {"method": "list", "points": [{"filter.sigma_scale": 2},
                                                              {"filter": {"type": "ekf", "state": "position"}}]}},
    'rail-oat.json': {"version": 1, "scenario": "rail-training1", "filter": {"type": "ekf"},
                      "sweep": {"method": "oat", "center": {"filter.sigma_scale": 1},
                                "parameters": {"filter.sigma_scale": {"min": 0.5, "max": 2, "steps": 3}}}},
    'rail-latin.json': {"version": 1, "scenario": "rail-sim", "filter": {"type": "ekf"},
                        "sweep": {"method": "latin", "samples": 4,
                                  "parameters": {"filter.process_noise_scale": {"min": 0.1, "max": 10, "scale": "log"}}}},
    'rail-inline.json': {"version": 1, "filter": {"type": "ekf", "sensors": ["sonar1"]},
                         "scenario": {"robot": "rail", "source": {"type": "recorded", "run": "enmt482/rail/training1.csv"}}},
    'lab-inline-sim.json': {"version": 1, "filter": {"type": "particle", "particles": 50}, "trials": 1,
                            "scenario": {"robot": "planar", "source": {"type": "simulated", "beacons": "enmt482/planar/beacon_map.csv",
                                                                       "path": "enmt482/planar/data.csv"},
                                         "events": [{"type": "kidnap", "step": 10}]}},
}
for k, v in specs.items():
    put('spec_planning', k, json.dumps(v))
put('spec_planning', 'overflow.json', '{"version":1,"scenario":"rail-sim","trials":1e309}')

# rail_csv: synthetic rows in the recorded format, one without truth (as test.csv), one bad cell.
hdr = ',time,range,velocity_command,raw_ir1,raw_ir2,raw_ir3,raw_ir4,sonar1,sonar2\n'
rows, x = [], 0.2
for i in range(12):
    x += 0.01
    rows.append('%d,%.3f,%.4f,0.1,%.3f,%.3f,%.3f,%.3f,%.4f,%.3f' % (i, 0.1 * i, x, 1.5 - x, 1.6 - x, 3.0 - x, 1.9 - x, x + 0.01, x))
put('rail_csv', 'small.csv', hdr + '\n'.join(rows) + '\n')
put('rail_csv', 'no_truth.csv', ',time,velocity_command,raw_ir1,raw_ir2,raw_ir3,raw_ir4,sonar1,sonar2\n' +
    '\n'.join(','.join(r.split(',')[:2] + r.split(',')[3:]) for r in rows) + '\n')
put('rail_csv', 'bad_cell.csv', hdr + rows[0] + '\n1,abc,0.2,0,1,1,1,1,1,1\n')

# planar_csv: a few steps, beacons seen on every other one, two sightings at one time.
ph = 'time_ns,velocity_command,rotation_command,map_x,map_y,map_theta,odom_x,odom_y,odom_theta,beacon_id,beacon_x,beacon_y,beacon_theta\n'
pr, t = [], 1506846691142647780
for i in range(10):
    t += 100000000
    b = '%d,%.3f,%.3f,%.3f' % (i % 3, 1.0 - 0.01 * i, 0.1, -1.5) if i % 2 == 0 else ',,,'
    pr.append('%d,0.1,0.0,%.3f,%.3f,0.0,%.3f,%.3f,0.0,%s' % (t, 0.01 * i, 0.0, 0.01 * i - 3.7, -0.7, b))
put('planar_csv', 'small.csv', ph + '\n'.join(pr) + '\n')
put('planar_csv', 'two_beacons.csv', ph + pr[0] + '\n' + pr[0].rsplit(',', 4)[0] + ',1,0.9,0.3,-1.58\n')

# beacon_map
bh = 'id,x,y,theta,c00,c01,c02,c10,c11,c12,c20,c21,c22\n'
put('beacon_map', 'three.csv', bh + ''.join('%d,%.2f,%.2f,%.2f,0.01,0,0,0,0.01,0,0,0,0.01\n' % (i, i * 1.0, 0.5 * i, 0.3 * i) for i in range(3)))
put('beacon_map', 'bad_cov.csv', bh + '0,1,2,3,0.01,0.5,0,0.5,0.01,0,0,0,0.01\n')

# map_yaml_pgm: map.yaml, a line '---', then a 6x4 P5 image.
yaml = 'image: m.pgm\nresolution: 0.5\norigin: [-1.0, 2.0, 0.0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n'
put('map_yaml_pgm', 'small', yaml.encode() + b'---\nP5\n# c\n6 4\n255\n' + bytes([254, 254, 0, 205, 254, 254] * 4))
put('map_yaml_pgm', 'negate', yaml.replace('negate: 0', 'negate: 1').encode() + b'---\nP5 6 4 255\n' + bytes(24))

# http_router: one request per route, as METHOD TARGET / headers / blank line / body.
auth = 'Authorization: Bearer fuzz-token\n'
spec = json.dumps({"version": 1, "scenario": "rail-sim", "filter": {"type": "ekf"}, "trials": 1, "seed": 1})
reqs = {
    'health': 'GET /v1/health\n\n',
    'metrics': 'GET /metrics\n\n',
    'jobs': 'GET /v1/jobs?status=queued&page_size=5\n' + auth + '\n',
    'jobs-page': 'GET /v1/jobs?page_token=abc\n' + auth + '\n',
    'post-job': 'POST /v1/jobs\n' + auth + 'Content-Type: application/json\nIdempotency-Key: k1\n\n' + spec,
    'post-unauth': 'POST /v1/jobs\n\n' + spec,
    'job': 'GET /v1/jobs/1\n' + auth + '\n',
    'result': 'GET /v1/jobs/1/result?format=csv\n' + auth + '\n',
    'cancel': 'POST /v1/jobs/1/cancel\n' + auth + '\n',
    'delete': 'DELETE /v1/jobs/1\n' + auth + '\n',
    'scenarios': 'GET /v1/scenarios\n' + auth + '\n',
    'filters': 'GET /v1/filters\n' + auth + '\n',
    'plots': 'GET /v1/jobs/1/plots\n' + auth + '\n',
    'trace': 'GET /v1/jobs/1/trace?point=0&trial=0\n' + auth + '\n',
    'compare': 'GET /v1/compare?baseline=1&current=2\n' + auth + '\n',
    'bad-method': 'PUT /v1/health\n\n',
}
for k, v in reqs.items():
    put('http_router', k, v)

# models_file and result_reader: made by the project's own binary.
if len(sys.argv) > 1:
    mcbench = os.path.abspath(sys.argv[1])
    with tempfile.TemporaryDirectory() as tmp:
        models = os.path.join(tmp, 'models.json')
        subprocess.run([mcbench, 'calibrate', '-o', models], check=True, stdout=subprocess.DEVNULL)
        put('models_file', 'calibrated.json', open(models).read())
        spec_path = os.path.join(tmp, 'spec.json')
        open(spec_path, 'w').write(json.dumps({"version": 1, "scenario": "rail-sim", "filter": {"type": "ekf"},
                                               "trials": 2, "seed": 1,
                                               "sweep": {"method": "grid", "parameters": {"filter.sigma_scale": {"values": [1, 2]}}}}))
        for shard in ('0/2', '1/2'):
            out = os.path.join(tmp, 'r.json')
            subprocess.run([mcbench, 'run', spec_path, '-o', out, '--shard', shard, '--quiet', '--threads', '1'],
                           check=True, stdout=subprocess.DEVNULL)
            put('result_reader', 'shard-%s.json' % shard[0], open(out).read())
