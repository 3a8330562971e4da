// Retargeting through the networks: the source brought onto its species' skeleton (the kinematic
// method when it is another rig), paced to the target by equal Froude number, encoded by its
// species' autoencoder, carried by a latent transfer model, decoded by the target's, and its feet
// locked to its own contacts (part 1's foot locking).
#pragma once
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "retarget/latent_transfer.h"
#include "retarget/model.h"
#include "transfer/retarget.h"

namespace puppetry::retarget {

struct NeuralModels {
  AeModel source, target;
  TransferModel map;
  std::string method;
  std::shared_ptr<std::mutex> network_mutex = std::make_shared<std::mutex>();
};

// From a models folder: CREATURE.pmodel for each autoencoder and METHOD/FROM-TO.map for the
// transfer. Throws motion::Error naming the missing or unfit file.
NeuralModels load_neural_models(const std::string& dir, const std::string& method, const std::string& source_creature,
                                const std::string& target_creature);

// `source` canonical, `source_body` its body (as for transfer::retarget). The output is on the
// target autoencoder's skeleton.
transfer::RetargetResult retarget_neural(const motion::Motion& source, const transfer::Body& source_body, const NeuralModels& models,
                                         const transfer::RetargetOptions& options);

// `source` as the networks read it: on the source autoencoder's skeleton (`species`, its body),
// through the kinematic method when it is another rig, paced to `target` by equal Froude number
// and resampled to the autoencoder's rate.
motion::Motion paced_species_clip(const motion::Motion& source, const transfer::Body& source_body, const AeModel& source_ae,
                                  const transfer::Body& species, const transfer::Body& target, const transfer::RetargetOptions& options);

// A real clip of the source species made into a training pair (`PairedClip::real`): `source_canonical`
// as the networks read it, and the kinematic method's carry of it onto `target_creature` at the same
// pace and rate (its footfalls the source's, its root's travel scaled by dynamic similarity).
PairedClip real_pair(const std::string& name, const motion::Motion& source_canonical, const transfer::Body& source_body,
                     const AeModel& source_ae, const std::string& source_creature, const std::string& target_creature);

// The file a transfer model is kept in, within a models folder.
std::string transfer_model_path(const std::string& dir, const std::string& method, const std::string& from, const std::string& to);

}  // namespace puppetry::retarget
