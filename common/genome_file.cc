#include "common/genome_file.h"

#include <fmt/format.h>
#include <google/protobuf/text_format.h>
#include <nlohmann/json.hpp>

#include "common/body_codec.h"
#include "common/proto_codec.h"
#include "common/text_format.h"

namespace molecube {

namespace {

Genome Decode(const v1::Genome& proto, const std::string& source, int gene_length) {
  Genome genome;
  if (Validity v = GenomeFromProto(proto, gene_length, &genome); !v.ok()) {
    throw InputError(fmt::format("{}: {}", source, v.Message()));
  }
  return genome;
}

}  // namespace

Genome ParseGenomeText(const std::string& text, const std::string& source, int gene_length) {
  v1::Genome proto;
  ParseTextFormat(text, source, &proto);
  return Decode(proto, source, gene_length);
}

Genome ParseGenomeJson(const std::string& text, const std::string& source, int gene_length) {
  nlohmann::json doc;
  try {
    doc = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    // parse_error, and out_of_range for a number too large for a double.
    throw InputError(fmt::format("{}: not valid JSON: {}", source, e.what()));
  }
  v1::Genome proto;
  try {
    std::vector<uint32_t> words;
    if (Validity v = BodyFromHex(doc.at("body").get<std::string>(), &words); !v.ok()) {
      throw InputError(fmt::format("{}: {}", source, v.Message()));
    }
    for (uint32_t w : words) proto.add_body(w);
    for (const nlohmann::json& directive : doc.at("directives")) {
      v1::Directive* d = proto.add_directives();
      for (const nlohmann::json& term : directive) {
        if (!term.is_array() || term.size() != 3) {
          throw InputError(fmt::format(
              "{}: directive {}: a sine term is [amplitude_steps, frequency_steps, phase_steps], "
              "got {}",
              source, proto.directives_size() - 1, term.dump()));
        }
        v1::SineTerm* t = d->add_terms();
        t->set_amplitude_steps(term[0].get<int32_t>());
        t->set_frequency_steps(term[1].get<int32_t>());
        t->set_phase_steps(term[2].get<uint32_t>());
      }
    }
  } catch (const nlohmann::json::exception& e) {
    throw InputError(fmt::format("{}: {}", source, e.what()));
  }
  return Decode(proto, source, gene_length);
}

Genome LoadGenomeFile(const std::string& path, int gene_length) {
  const std::string text = ReadFile(path);
  const size_t first = text.find_first_not_of(" \t\r\n");
  if (first == std::string::npos) throw InputError(fmt::format("{}: the file is empty", path));
  return text[first] == '{' ? ParseGenomeJson(text, path, gene_length)
                            : ParseGenomeText(text, path, gene_length);
}

std::string GenomeToText(const Genome& genome) {
  std::string text;
  google::protobuf::TextFormat::PrintToString(GenomeToProto(genome), &text);
  return text;
}

nlohmann::json GenomeToJson(const Genome& genome) {
  nlohmann::json directives = nlohmann::json::array();
  for (const Module& module : genome.modules) {
    nlohmann::json terms = nlohmann::json::array();
    for (const SineTerm& t : module.directive.terms) {
      terms.push_back({t.amplitude_steps, t.frequency_steps, t.phase_steps});
    }
    directives.push_back(terms);
  }
  return {{"body", BodyToHex(EncodeBody(genome))}, {"directives", directives}};
}

}  // namespace molecube
