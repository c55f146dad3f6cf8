! Module tetmesh_motion_calls of the Fortran bindings (module tetmesh re-exports it): tangled meshes,
! moving nodes, point location and field transfer.
! The conventions of every wrapper are in tetmesh.f90.
module tetmesh_motion_calls
  use, intrinsic :: iso_c_binding
  use tetmesh_c
  use tetmesh_base
  implicit none
  private

  public :: tetmesh_create_flags, tetmesh_read_flags, tetmesh_set_nodes, tetmesh_displace
  public :: tetmesh_locator_create, tetmesh_locate, tetmesh_locator_destroy
  public :: tetmesh_transfer_nodal, tetmesh_transfer_cell

contains

  ! ---- moving nodes, tangled meshes, point location, field transfer ----

  ! tetmesh_create with flags (TETMESH_ALLOW_INVERTED keeps inverted tets as given).
  subroutine tetmesh_create_flags(mesh, nnodes, xyz, ntets, tets, flags, refs, stat)
    type(tetmesh_mesh), intent(out) :: mesh
    integer(c_int64_t), intent(in) :: nnodes, ntets
    real(c_double), intent(in) :: xyz(3, *)
    integer(c_int32_t), intent(in) :: tets(4, *)
    integer, intent(in) :: flags
    integer(c_int32_t), intent(in), optional, target :: refs(*)
    integer, intent(out), optional :: stat
    type(c_ptr) :: refs_ptr

    refs_ptr = c_null_ptr
    if (present(refs)) refs_ptr = c_loc(refs(1))
    call finish(c_create_flags(mesh%handle, 1_c_int, nnodes, xyz, ntets, tets, refs_ptr, &
                               int(flags, c_int)), stat)
  end subroutine tetmesh_create_flags

  ! tetmesh_read with flags; index base 1.
  subroutine tetmesh_read_flags(mesh, path, flags, stat)
    type(tetmesh_mesh), intent(out) :: mesh
    character(len=*), intent(in) :: path
    integer, intent(in) :: flags
    integer, intent(out), optional :: stat
    integer(c_int) :: status

    status = c_read_flags(c_str(path), int(flags, c_int), mesh%handle)
    call adopt_base_1(mesh%handle, status)
    call finish(status, stat)
  end subroutine tetmesh_read_flags

  ! Replaces every coordinate (nnodes must be the mesh's node count); may invert tets.
  subroutine tetmesh_set_nodes(mesh, nnodes, xyz, stat)
    type(tetmesh_mesh), intent(inout) :: mesh
    integer(c_int64_t), intent(in) :: nnodes
    real(c_double), intent(in) :: xyz(3, *)
    integer, intent(out), optional :: stat
    call finish(c_set_nodes(mesh%handle, nnodes, xyz), stat)
  end subroutine tetmesh_set_nodes

  ! Moves every node by achieved * disp(:, i), achieved the largest fraction in [0, 1] the mesh
  ! can follow (smoothing in between; options: sweeps, beta). stat TETMESH_STOPPED_EARLY when
  ! only a part was applied.
  subroutine tetmesh_displace(mesh, nnodes, disp, achieved, options, stat)
    type(tetmesh_mesh), intent(inout) :: mesh
    integer(c_int64_t), intent(in) :: nnodes
    real(c_double), intent(in) :: disp(3, *)
    real(c_double), intent(out) :: achieved
    type(tetmesh_options), intent(in), optional :: options
    integer, intent(out), optional :: stat
    call finish(c_displace(mesh%handle, nnodes, disp, params_handle(options), achieved), stat)
  end subroutine tetmesh_displace

  subroutine tetmesh_locator_create(mesh, locator, stat)
    type(tetmesh_mesh), intent(in) :: mesh
    type(tetmesh_locator), intent(out) :: locator
    integer, intent(out), optional :: stat
    call finish(c_locator_create(mesh%handle, locator%handle), stat)
  end subroutine tetmesh_locator_create

  ! For points xyz(:, i), i = 1..n: tet(i) (1-based for meshes made by this module), the
  ! barycentric coordinates bary(:, i) and distance(i) (0 inside, else to the nearest hull
  ! point, which the tet and bary then describe).
  subroutine tetmesh_locate(locator, n, xyz, tet, bary, distance, stat)
    type(tetmesh_locator), intent(in) :: locator
    integer(c_int64_t), intent(in) :: n
    real(c_double), intent(in) :: xyz(3, *)
    integer(c_int32_t), intent(inout) :: tet(*)
    real(c_double), intent(inout), optional, target :: bary(4, *)
    real(c_double), intent(inout), optional, target :: distance(*)
    integer, intent(out), optional :: stat
    type(c_ptr) :: bary_ptr, distance_ptr

    bary_ptr = c_null_ptr
    distance_ptr = c_null_ptr
    if (present(bary)) bary_ptr = c_loc(bary(1, 1))
    if (present(distance)) distance_ptr = c_loc(distance(1))
    call finish(c_locate(locator%handle, n, xyz, tet, bary_ptr, distance_ptr), stat)
  end subroutine tetmesh_locate

  subroutine tetmesh_locator_destroy(locator, stat)
    type(tetmesh_locator), intent(inout) :: locator
    integer, intent(out), optional :: stat
    call c_locator_destroy(locator%handle)
    locator%handle = c_null_ptr
    call finish(TETMESH_OK, stat)
  end subroutine tetmesh_locator_destroy

  ! Nodal fields src(ncomp, nnodes of from) onto dst(ncomp, nnodes of to) by linear
  ! interpolation; the array sizes are checked against the meshes.
  subroutine tetmesh_transfer_nodal(from, to, src, dst, n_outside, stat)
    type(tetmesh_mesh), intent(in) :: from, to
    real(c_double), intent(in), contiguous :: src(:, :)
    real(c_double), intent(inout), contiguous :: dst(:, :)
    integer(c_int64_t), intent(out), optional :: n_outside
    integer, intent(out), optional :: stat
    integer(c_int64_t) :: outside

    call finish(c_transfer_nodal(from%handle, to%handle, int(size(src, 1), c_int), &
                                 int(size(src), c_int64_t), src, int(size(dst), c_int64_t), dst, &
                                 outside), stat)
    if (present(n_outside)) n_outside = outside
  end subroutine tetmesh_transfer_nodal

  ! Cell fields src(ncomp, ntets of from) onto dst(ncomp, ntets of to): the old tet holding
  ! each new centroid.
  subroutine tetmesh_transfer_cell(from, to, src, dst, stat)
    type(tetmesh_mesh), intent(in) :: from, to
    real(c_double), intent(in), contiguous :: src(:, :)
    real(c_double), intent(inout), contiguous :: dst(:, :)
    integer, intent(out), optional :: stat
    call finish(c_transfer_cell(from%handle, to%handle, int(size(src, 1), c_int), &
                                int(size(src), c_int64_t), src, int(size(dst), c_int64_t), dst), &
                stat)
  end subroutine tetmesh_transfer_cell

end module tetmesh_motion_calls
