// molecube-worker: a stateless simulation server. Connects to a master,
// evaluates the genomes it is sent in T threads, and sends the fitness back.
#include "worker/worker_cli.h"

int main(int argc, char** argv) {
  return molecube::WorkerMain(argc, argv);
}
