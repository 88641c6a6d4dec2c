# The workers: a Deployment whose replica count is the scaling knob
#   kubectl scale deployment molecube-worker --replicas=50
# Each pod is one worker using its CPU request as threads. The health file
# is rewritten every heartbeat: liveness checks that it is fresh (the I/O
# loop runs), readiness that the worker is connected to the master.
apiVersion: apps/v1
kind: Deployment
metadata:
  name: molecube-worker
spec:
  replicas: 4
  selector:
    matchLabels:
      app: molecube-worker
  template:
    metadata:
      labels:
        app: molecube-worker
    spec:
      terminationGracePeriodSeconds: 60
      securityContext:
        fsGroup: 1000
      containers:
        - name: worker
          image: molecube-evo:latest
          command: [molecube-worker, --connect, "tcp://molecube-master:5555", --threads, "4",
                    --curve-secret, /keys/worker.secret, --master-key, /keys/master.public,
                    --master-timeout, "600", --health-file, /tmp/health]
          readinessProbe:
            exec:
              command: [sh, -c, "grep -q '^connected' /tmp/health"]
            periodSeconds: 5
          livenessProbe:
            exec:
              command: [sh, -c, "test $(( $(date +%s) - $(stat -c %Y /tmp/health) )) -lt 30"]
            initialDelaySeconds: 20
            periodSeconds: 15
          resources:
            requests:
              cpu: "4"
              memory: 512Mi
            limits:
              cpu: "4"
          volumeMounts:
            - name: keys
              mountPath: /keys
              readOnly: true
      volumes:
        - name: keys
          secret:
            secretName: molecube-keys
            defaultMode: 0440  # readable through fsGroup 1000, not by others
