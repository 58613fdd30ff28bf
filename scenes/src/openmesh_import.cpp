#include "openmesh_import.h"

// OpenMesh's VectorT default constructor leaves its values uninitialized by design, and GCC 12
// reports it from every property push_back that this file instantiates.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif

#include <OpenMesh/Core/IO/MeshIO.hh>
#include <OpenMesh/Core/IO/importer/ImporterT.hh>
#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>

#include "openmesh_log.h"
#include "ssao/scenes/reference.h"

namespace ssao {
namespace detail {

namespace {

using OmMesh = OpenMesh::TriMesh_ArrayKernelT<>;

Mesh to_flat(const OmMesh& om) {
    Mesh mesh;
    mesh.positions.reserve(om.n_vertices());
    for (const auto vh : om.vertices()) {
        const auto& p = om.point(vh);
        mesh.positions.emplace_back(p[0], p[1], p[2]);
    }
    mesh.indices.reserve(3 * om.n_faces());
    for (const auto fh : om.faces())
        for (const auto vh : om.fv_range(fh))
            mesh.indices.push_back(static_cast<uint32_t>(vh.idx()));
    return mesh;
}

} // namespace

Imported import_with_openmesh(const ParsedMesh& parsed) {
    OmMesh om;
    OpenMeshLogCapture capture;
    {
        OpenMesh::IO::ImporterT<OmMesh> importer(om);
        const size_t nv = parsed.positions.size();
        const size_t nf = parsed.polygon_count();
        om.reserve(nv, nv + nf, nf);
        for (const glm::vec3& p : parsed.positions)
            importer.add_vertex(OpenMesh::Vec3f(p.x, p.y, p.z));
        OpenMesh::IO::BaseImporter::VHandles handles;
        for (size_t f = 0; f < nf; ++f) {
            handles.clear();
            for (size_t i = parsed.polygon_starts[f]; i < parsed.polygon_starts[f + 1]; ++i)
                handles.emplace_back(static_cast<int>(parsed.polygon_indices[i]));
            importer.add_face(handles);
        }
    }
    Imported out;
    out.openmesh_log = capture.text();
    out.mesh = to_flat(om);
    out.file_vertices = parsed.positions.size();
    return out;
}

} // namespace detail

Mesh read_mesh_with_openmesh(const std::filesystem::path& path) {
    OpenMesh::TriMesh_ArrayKernelT<> om;
    om.request_vertex_normals();
    OpenMesh::IO::Options options = OpenMesh::IO::Options::VertexNormal;
    bool ok;
    {
        detail::OpenMeshLogCapture capture;
        ok = OpenMesh::IO::read_mesh(om, path.string(), options);
    }
    if (!ok) throw Error(path.string() + ": OpenMesh's read_mesh failed");
    Mesh mesh = detail::to_flat(om);
    if (options.vertex_has_normal()) {
        mesh.normals.reserve(om.n_vertices());
        for (const auto vh : om.vertices()) {
            const auto& n = om.normal(vh);
            mesh.normals.emplace_back(n[0], n[1], n[2]);
        }
    }
    return mesh;
}

} // namespace ssao
