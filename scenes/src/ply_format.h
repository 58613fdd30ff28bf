// PLY internals shared by the header parser and the body readers.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace ssao::detail::ply {

enum class Type { i8, u8, i16, u16, i32, u32, f32, f64 };

inline size_t type_size(Type t) {
    switch (t) {
    case Type::i8:
    case Type::u8:
        return 1;
    case Type::i16:
    case Type::u16:
        return 2;
    case Type::i32:
    case Type::u32:
    case Type::f32:
        return 4;
    case Type::f64:
        return 8;
    }
    return 0;
}

inline bool is_integer(Type t) {
    return t != Type::f32 && t != Type::f64;
}

enum class Role { other, x, y, z, nx, ny, nz, indices };

struct Property {
    std::string name;
    Type type = Type::f32;
    bool is_list = false;
    Type count_type = Type::u8;
    Role role = Role::other;
};

struct Element {
    std::string name;
    unsigned long long count = 0;
    std::vector<Property> properties;
    size_t line = 0;
};

enum class Format { ascii, little, big };

struct Header {
    Format format = Format::ascii;
    std::vector<Element> elements;
    size_t body_offset = 0;
    int vertex = -1, face = -1; // element indices
    bool has_normals = false;
};

// Parses and checks the header: the elements the mesh needs, and counts that fit the file.
Header parse_header(const std::string& file, std::string_view bytes);

} // namespace ssao::detail::ply
