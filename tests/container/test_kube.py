#!/usr/bin/python3
"""deploy/k8s/ played by podman. Debian's podman (4.3) plays Pods and
Deployments but not Jobs, ignores Services, and is unreliable with more than
one replica; so the test plays workers.yaml with one replica, and the master
Job's pod template as a Pod that it generates from master.yaml, with the
manifest's PersistentVolumeClaim. Two more changes, each for a podman 4.3
bug: the key Secret's volume becomes a read-only hostPath of the same files
(podman writes a Secret's data still base64-encoded, and crashes on a
secret volume without `optional`), and the Service's name resolves to the
master pod through a host alias (podman has no Services). All pods on one
podman network. The run ends with the local run's digest in the claimed volume,
and the probes' commands succeed inside the running containers."""
import json
import os
import re
import subprocess
import tempfile
import time
import unittest

import yaml

from container_harness import (GENERATIONS, IMAGE, QUICK, SOURCE, assert_same_run, logs, main,
                               make_keys, podman, wait_exit)

NETWORK = "molecube-test-kube"
MASTER_POD, WORKER_POD = "molecube-master", "molecube-worker-pod-0"


def manifest(name):
    with open(os.path.join(SOURCE, "deploy", "k8s", name)) as f:
        return [doc for doc in yaml.safe_load_all(f) if doc]


def containers(docs):
    for doc in docs:
        spec = doc["spec"].get("template", {}).get("spec", doc["spec"])
        yield from spec.get("containers", [])


def for_podman(docs, keys):
    """The manifests name molecube-evo:latest in a registry: here it is the
    fixture's local image, never pulled. The key Secret: a hostPath."""
    for container in containers(docs):
        container["image"] = IMAGE
        container["imagePullPolicy"] = "Never"
    for doc in docs:
        spec = doc["spec"].get("template", {}).get("spec", doc["spec"])
        for volume in spec.get("volumes", []):
            if volume.get("secret", {}).get("secretName") == "molecube-keys":
                del volume["secret"]
                volume["hostPath"] = {"path": keys, "type": "Directory"}


def master_pod(master_docs, keys):
    """master.yaml's PersistentVolumeClaim, and its Job's pod template as a
    Pod, running the demo for a few generations instead of the paper."""
    claim = next(d for d in master_docs if d["kind"] == "PersistentVolumeClaim")
    job = next(d for d in master_docs if d["kind"] == "Job")
    template = job["spec"]["template"]
    pod = {"apiVersion": "v1", "kind": "Pod",
           "metadata": {"name": job["metadata"]["name"], "labels": template["metadata"]["labels"]},
           "spec": template["spec"]}
    command = pod["spec"]["containers"][0]["command"]
    assert command[0] == "molecube-run-master" and command[1].endswith("/paper.pbtxt"), command
    command[1:3] = [QUICK, "/runs/quick"]
    command += ["--generations", str(GENERATIONS)]
    docs = [claim, pod]
    for_podman(docs, keys)
    return docs


def worker_deployment(worker_docs, master_ip, keys):
    deployment = next(d for d in worker_docs if d["kind"] == "Deployment")
    deployment["spec"]["replicas"] = 1
    # The Service molecube-master: its name, pointing at the master pod.
    deployment["spec"]["template"]["spec"]["hostAliases"] = [{"ip": master_ip, "hostnames": ["molecube-master"]}]
    for_podman([deployment], keys)
    return [deployment]


def play(docs, scratch, name):
    path = os.path.join(scratch, name)
    with open(path, "w") as f:
        yaml.safe_dump_all(docs, f, sort_keys=False)
    return podman("kube", "play", "--network", NETWORK, path, timeout=300)


def exec_probe(container, probe):
    return podman("exec", container, *probe["exec"]["command"], check=False, timeout=60)


class Kube(unittest.TestCase):
    def clean(self):
        for pod in (MASTER_POD, WORKER_POD):
            podman("pod", "rm", "--force", pod, check=False)
        podman("volume", "rm", "--force", "molecube-runs", check=False)
        podman("network", "rm", "--force", NETWORK, check=False)

    def setUp(self):
        self.clean()
        podman("network", "create", NETWORK)

    def tearDown(self):
        self.clean()

    def test_manifests_serve_a_run(self):
        scratch = tempfile.mkdtemp(prefix="molecube-kube-")
        keys = make_keys(os.path.join(scratch, "keys"))
        master_docs, worker_docs = manifest("master.yaml"), manifest("workers.yaml")
        play(master_pod(master_docs, keys), scratch, "master.yaml")
        master = f"{MASTER_POD}-master"
        inspect = json.loads(podman("inspect", master).stdout)[0]
        master_ip = next(iter(inspect["NetworkSettings"]["Networks"].values()))["IPAddress"]
        play(worker_deployment(worker_docs, master_ip, keys), scratch, "workers.yaml")
        worker = next(name for name in podman("ps", "--format", "{{.Names}}").stdout.split()
                      if name.startswith("molecube-worker-pod") and not name.endswith("-infra"))

        # The probes, as the kubelet would run them, while the run goes on.
        worker_spec = next(containers(worker_docs))
        deadline = time.time() + 60
        while exec_probe(worker, worker_spec["readinessProbe"]).returncode != 0:
            self.assertLess(time.time(), deadline, "the worker never became ready\n" + logs(worker))
            time.sleep(1)
        self.assertEqual(exec_probe(worker, worker_spec["livenessProbe"]).returncode, 0, logs(worker))
        master_spec = next(containers([d for d in master_docs if d["kind"] == "Job"]))
        for probe in ("readinessProbe", "livenessProbe"):
            port = master_spec[probe]["tcpSocket"]["port"]
            connect = podman("exec", worker, "bash", "-c", f"exec 3<>/dev/tcp/molecube-master/{port}", check=False)
            self.assertEqual(connect.returncode, 0, f"master {probe}: {connect.stderr}")

        self.assertEqual(wait_exit(master, timeout=900), 0, logs(master) + logs(worker))
        self.assertRegex(logs(master), r"worker \S+ joined")
        volume = podman("volume", "inspect", "molecube-runs", "--format", "{{.Mountpoint}}").stdout.strip()
        assert_same_run(self, os.path.join(volume, "quick", "summary.json"))


if __name__ == "__main__":
    main()
