#include "models/model_file.h"

namespace obsverify {

std::shared_ptr<const ModelFile> ParseModelFile(std::string_view, const std::string& source_name,
                                                std::string* error) {
  *error = source_name + ": model files are not supported yet";
  return nullptr;
}

std::shared_ptr<const ModelFile> LoadModelFile(const std::string& path, std::string* error) {
  return ParseModelFile("", path, error);
}

}  // namespace obsverify
