#include "solvers/file_model.h"

namespace obsverify {

std::shared_ptr<const Model> MakeFileModel(std::shared_ptr<const ModelFile>) { return nullptr; }

const Model* LoadFileModel(const std::string& path, std::string* error) {
  const std::shared_ptr<const ModelFile> file = LoadModelFile(path, error);
  if (file == nullptr) return nullptr;
  *error = path + ": model files are not runnable yet";
  return nullptr;
}

}  // namespace obsverify
