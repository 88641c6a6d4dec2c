# The master: a Job that runs the experiment to the end (a pod restarted
# after a crash or an eviction resumes from the last saved generation), a
# volume for the run dir, and the Service workers connect to. Keys come from
# the Secret molecube-keys (see docs/deploy.md):
#   kubectl create secret generic molecube-keys --from-file=keys/
#   kubectl apply -f deploy/k8s/master.yaml -f deploy/k8s/workers.yaml
apiVersion: v1
kind: PersistentVolumeClaim
metadata:
  name: molecube-runs
spec:
  accessModes: [ReadWriteOnce]
  resources:
    requests:
      storage: 5Gi
---
apiVersion: v1
kind: Service
metadata:
  name: molecube-master
spec:
  selector:
    app: molecube-master
  ports:
    - name: workers
      port: 5555
      targetPort: 5555
---
apiVersion: batch/v1
kind: Job
metadata:
  name: molecube-master
spec:
  backoffLimit: 20
  template:
    metadata:
      labels:
        app: molecube-master
    spec:
      restartPolicy: OnFailure
      securityContext:
        fsGroup: 1000
      containers:
        - name: master
          image: molecube-evo:latest
          command: [molecube-run-master, /usr/share/molecube-evo/experiments/paper.pbtxt, /runs/paper,
                    --bind, "tcp://0.0.0.0:5555", --workers, "0",
                    --curve-secret, /keys/master.secret, --allow-keys, /keys/worker.public]
          ports:
            - containerPort: 5555
          readinessProbe:
            tcpSocket:
              port: 5555
            periodSeconds: 5
          livenessProbe:
            tcpSocket:
              port: 5555
            initialDelaySeconds: 30
            periodSeconds: 20
          resources:
            requests:
              cpu: "1"
              memory: 1Gi
          volumeMounts:
            - name: runs
              mountPath: /runs
            - name: keys
              mountPath: /keys
              readOnly: true
      volumes:
        - name: runs
          persistentVolumeClaim:
            claimName: molecube-runs
        - name: keys
          secret:
            secretName: molecube-keys
            defaultMode: 0440  # readable through fsGroup 1000, not by others
