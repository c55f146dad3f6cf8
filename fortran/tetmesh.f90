! Fortran bindings of the tetmesh C API (tetmesh.h), ABI 0.2.
!
! Module tetmesh_c (tetmesh_c.f90) binds every C function with bind(C, name="tetmesh_..."):
! no name mangling, no C helper. This module wraps them: handles are type(c_ptr) in derived
! types, input arrays are assumed-size (xyz(3,*), tets(4,*)), output arrays assumed-shape
! contiguous (xyz(:,:), per_tet(:)) so that every getter passes size(array) as the C
! capacity: a too-small array gets TETMESH_ERROR_BUFFER_TOO_SMALL, never an overflow.
! Meshes made here use index base 1 (tetmesh_read and tetmesh_generate_tetgen switch the
! handle to base 1; tetmesh_set_index_base changes it).
!
! Every wrapper takes an optional "stat": it receives the tetmesh_status (0 ok, > 0 partial
! success, < 0 error). Without "stat" an error ends the program with error stop and the
! library's message (tetmesh_last_error).
!
! The wrappers live in four modules that this one re-exports: tetmesh_base (constants, handle
! types, version, errors, options), tetmesh_mesh_calls (meshes, optimization, quality,
! getters), tetmesh_sizing_calls (sizing, adaptation, generation) and tetmesh_motion_calls
! (tangled meshes, moving nodes, location, transfer). Callers `use tetmesh` only.
module tetmesh
  use tetmesh_base
  use tetmesh_mesh_calls
  use tetmesh_sizing_calls
  use tetmesh_motion_calls
  implicit none
  public
  private :: c_str, finish, adopt_base_1, params_handle
end module tetmesh
