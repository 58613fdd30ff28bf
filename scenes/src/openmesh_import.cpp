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
#include "text_io.h"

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

Imported import_with_openmesh(const std::string& file, const ParsedMesh& parsed) {
    OmMesh om;
    Imported out;
    // The vertices of each face that add_face creates, in the same order as to_flat lists them.
    std::vector<uint32_t> face_vertices;
    OpenMeshLogCapture capture;
    {
        OpenMesh::IO::ImporterT<OmMesh> importer(om);
        const size_t nv = parsed.positions.size();
        const size_t nf = parsed.polygon_count();
        om.reserve(nv, nv + nf, nf);
        out.corners.reserve(parsed.polygon_indices.size());
        face_vertices.reserve(parsed.polygon_indices.size());
        for (const glm::vec3& p : parsed.positions)
            importer.add_vertex(OpenMesh::Vec3f(p.x, p.y, p.z));
        // slot[v]: the position of file vertex v in the polygon being added (its vertices are
        // distinct, so this is unambiguous).
        std::vector<uint32_t> slot(nv);
        OpenMesh::IO::BaseImporter::VHandles handles;
        for (size_t f = 0; f < nf; ++f) {
            const size_t start = parsed.polygon_starts[f], end = parsed.polygon_starts[f + 1];
            handles.clear();
            for (size_t i = start; i < end; ++i) {
                handles.emplace_back(static_cast<int>(parsed.polygon_indices[i]));
                slot[parsed.polygon_indices[i]] = static_cast<uint32_t>(i - start);
            }
            const size_t faces_before = om.n_faces(), vertices_before = om.n_vertices();
            importer.add_face(handles);
            // The fan's triangles that OpenMesh accepted use the polygon's vertices; when it
            // refuses the fan's last one it adds the whole polygon again on fresh copies of its
            // vertices, created in corner order.
            for (size_t t = faces_before; t < om.n_faces(); ++t)
                for (const auto vh : om.fv_range(OmMesh::FaceHandle(static_cast<int>(t)))) {
                    const size_t v = static_cast<size_t>(vh.idx());
                    const size_t j = v >= vertices_before ? v - vertices_before
                                     : v < nv             ? slot[v]
                                                          : end - start;
                    if (j >= end - start || (v < vertices_before && handles[j].idx() != vh.idx()))
                        fail(file, "OpenMesh's importer made a face that is not of polygon " +
                                       std::to_string(f));
                    out.corners.push_back(start + j);
                    face_vertices.push_back(static_cast<uint32_t>(v));
                }
        }
    }
    out.openmesh_log = capture.text();
    out.mesh = to_flat(om);
    if (out.mesh.indices != face_vertices)
        fail(file, "OpenMesh's faces changed their corners after they were added");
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
