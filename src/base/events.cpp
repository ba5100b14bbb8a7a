#include "base/events.hpp"

namespace icepd {

Events g_ev;

PetscErrorCode register_log_events() {
  PetscClassId cid;
  PetscFunctionBeginUser;
  PetscCall(PetscClassIdRegister("IcePD", &cid));
  PetscCall(PetscLogStageRegister("PD setup", &g_ev.setup));
  PetscCall(PetscLogStageRegister("PD bond build", &g_ev.bonds));
  PetscCall(PetscLogStageRegister("PD solve", &g_ev.solve));
  PetscCall(PetscLogEventRegister("PDBondForce", cid, &g_ev.force));
  PetscCall(PetscLogEventRegister("PDPack", cid, &g_ev.pack));
  PetscCall(PetscLogEventRegister("PDBondCommit", cid, &g_ev.commit));
  PetscCall(PetscLogEventRegister("PDEnergy", cid, &g_ev.energy));
  PetscCall(PetscLogEventRegister("PDOutput", cid, &g_ev.output));
  PetscCall(PetscLogEventRegister("PDBondBuild", cid, &g_ev.build));
  PetscCall(PetscLogEventRegister("PDContact", cid, &g_ev.contact));
  PetscCall(PetscLogEventRegister("PDHalo", cid, &g_ev.halo));
  PetscCall(PetscLogEventRegister("PDPartition", cid, &g_ev.partition));
  PetscCall(PetscLogEventRegister("PDRepulsion", cid, &g_ev.repulsion));
  PetscCall(PetscLogEventRegister("PDRepulsionList", cid, &g_ev.repulsion_list));
  PetscCall(PetscLogEventRegister("PDStepEstimate", cid, &g_ev.step_estimate));
  PetscCall(PetscLogEventRegister("PDAccel", cid, &g_ev.accel));
  PetscCall(PetscLogEventRegister("PDPostStep", cid, &g_ev.post_step));
  PetscCall(PetscLogEventRegister("PDMonitor", cid, &g_ev.monitor));
  PetscFunctionReturn(0);
}

} // namespace icepd
