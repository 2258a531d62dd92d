#pragma once
// `cti run` across the ranks of an MPI launch (mpirun, srun).
//
// Rank 0 prepares the output folder and is its only writer: runs.jsonl, results.csv, figures,
// summary.md. It hands out cases one at a time as ranks become free (a long case holds up only
// its own rank) and runs cases with jobs of its own meanwhile. Every other rank runs the cases
// it is given, `jobs` at a time, and sends back each record with the files it drew. So the
// folder, its atomic writes, --resume and --force behave as in a one-process run; only rank 0
// needs the output folder, while every rank reads the experiment and scenario files at the
// same path.
//
// Every rank sends a heartbeat each second. A rank that stays silent for the rank timeout is
// taken as lost and its cases are handed out again; a record that arrives later for a case
// recorded already is dropped, so no case is recorded twice. (Whether a job outlives a lost
// rank is the launcher's decision: Open MPI's mpirun ends the whole job unless started with
// --enable-recovery.) MPI itself stays in cluster.cpp.
#include <memory>
#include <string>
#include <vector>

#include "experiments/runner/experiment.hpp"
#include "experiments/runner/runner.hpp"

namespace cti {

// Whether this cti was built with MPI (CTI_WITH_MPI).
bool built_with_mpi();
// How many processes the launcher started, from its environment (Open MPI, PMIx, PMI, Slurm's
// srun); 1 when no launcher started this process.
int announced_ranks();

class Cluster {
 public:
  // Joins the launch (MPI_Init). Throws std::runtime_error when cti was built without MPI.
  static std::unique_ptr<Cluster> join();
  // Rank 0: releases ranks still waiting for cases (so an error on rank 0 ends every rank);
  // then MPI_Finalize.
  ~Cluster();
  Cluster(const Cluster&) = delete;
  Cluster& operator=(const Cluster&) = delete;

  int rank() const;
  int size() const;
  const std::string& host() const;
  int ranks_on_host() const;  // ranks of the launch on this machine, this one included
  std::vector<std::string> hosts() const;  // every machine of the launch, once each

  // Collective. Each rank says why it could not load the experiment ("" when it could) and
  // which cases it expands to. Returns "" when every rank loaded the same cases, else what went
  // wrong, naming the rank and host.
  std::string agree(const std::string& load_error, const std::vector<ExperimentCase>& cases);

  // Rank 0: the other ranks as runners of cases for run_experiment (RunOptions::remote).
  std::unique_ptr<RemoteCaseRunners> runners(double rank_timeout_s);

  // The other ranks: runs the cases rank 0 hands out, `jobs` at a time, until rank 0 says stop.
  // Throws when rank 0 stays silent for rank_timeout_s. A signal to the launch is rank 0's to
  // act on: it stops handing out and releases this rank once its running cases are back.
  void work(const Experiment& e, const std::vector<ExperimentCase>& cases, int jobs, double rank_timeout_s);

  struct State;

 private:
  Cluster();
  std::unique_ptr<State> s_;
};

}  // namespace cti
