// The XML side of reading SVG boundaries (svg_reader.cpp): parsing a drawing with libxml2
// safely (no network, no entities, bounded depth and size), expanding <use>, and refusing,
// with the element and its line named, what would otherwise be dropped or misread.
#pragma once

#include <libxml/parser.h>
#include <libxml/tree.h>

#include <memory>
#include <optional>
#include <string>

#include "bixels/svg_reader.hpp"

namespace bixels::svg {

struct XmlDocument {
    std::unique_ptr<xmlParserCtxt, void (*)(xmlParserCtxtPtr)> context{xmlNewParserCtxt(), xmlFreeParserCtxt};
    std::unique_ptr<xmlDoc, void (*)(xmlDocPtr)> doc{nullptr, xmlFreeDoc};
};

// The value of an attribute, without or in the given namespace.
std::optional<std::string> attribute(const xmlNode* el, const char* name, const char* ns = nullptr);

// "line 3: <path id='a'>": an element as messages name it.
std::string element_name(const xmlNode* el);

// The file's bytes, refused over kSvgMaxBytes before they are read.
std::string read_file(const std::string& path);

// The checked document of `data` (read from `path`, which messages name), its <use>
// elements expanded and every element in SVG's namespace, under the depth limit and
// `limits` (its points as written, shapes and elements).
XmlDocument parse_document(const std::string& path, const std::string& data, const SvgLimits& limits);

}  // namespace bixels::svg
