! Module tetmesh_mesh_calls of the Fortran bindings (module tetmesh re-exports it): meshes from arrays and files,
! constraints, optimization, quality and the array getters.
! The conventions of every wrapper are in tetmesh.f90.
module tetmesh_mesh_calls
  use, intrinsic :: iso_c_binding
  use tetmesh_c
  use tetmesh_base
  implicit none
  private

  public :: tetmesh_create, tetmesh_destroy, tetmesh_clone, tetmesh_set_index_base
  public :: tetmesh_get_index_base, tetmesh_read, tetmesh_generate_tetgen, tetmesh_write
  public :: tetmesh_set_boundary, tetmesh_set_fixed_nodes, tetmesh_optimize
  public :: tetmesh_set_log_callback, tetmesh_cost, tetmesh_tet_measure, tetmesh_quality
  public :: tetmesh_check, tetmesh_get_sizes, tetmesh_get_nodes, tetmesh_get_tets
  public :: tetmesh_get_boundary_sizes, tetmesh_get_boundary, tetmesh_get_fixed_node_count
  public :: tetmesh_get_fixed_nodes

contains

  ! ---- handles and files ----

  ! Mesh from arrays in index base 1; refs (region per tet) optional. No copies are made here.
  subroutine tetmesh_create(mesh, nnodes, xyz, ntets, tets, refs, stat)
    type(tetmesh_mesh), intent(out) :: mesh
    integer(c_int64_t), intent(in) :: nnodes, ntets
    real(c_double), intent(in) :: xyz(3, *)
    integer(c_int32_t), intent(in) :: tets(4, *)
    integer(c_int32_t), intent(in), optional, target :: refs(*)
    integer, intent(out), optional :: stat
    type(c_ptr) :: refs_ptr

    refs_ptr = c_null_ptr
    if (present(refs)) refs_ptr = c_loc(refs(1))
    call finish(c_create(mesh%handle, 1_c_int, nnodes, xyz, ntets, tets, refs_ptr), stat)
  end subroutine tetmesh_create

  subroutine tetmesh_destroy(mesh, stat)
    type(tetmesh_mesh), intent(inout) :: mesh
    integer, intent(out), optional :: stat
    call c_destroy(mesh%handle)
    mesh%handle = c_null_ptr
    call finish(TETMESH_OK, stat)
  end subroutine tetmesh_destroy

  ! Deep copy of mesh (index base and log sink included) into copy.
  subroutine tetmesh_clone(mesh, copy, stat)
    type(tetmesh_mesh), intent(in) :: mesh
    type(tetmesh_mesh), intent(out) :: copy
    integer, intent(out), optional :: stat
    call finish(c_clone(mesh%handle, copy%handle), stat)
  end subroutine tetmesh_clone

  ! Index base (0 or 1) of every id going in and out of this handle from now on.
  subroutine tetmesh_set_index_base(mesh, index_base, stat)
    type(tetmesh_mesh), intent(inout) :: mesh
    integer, intent(in) :: index_base
    integer, intent(out), optional :: stat
    call finish(c_set_index_base(mesh%handle, int(index_base, c_int)), stat)
  end subroutine tetmesh_set_index_base

  subroutine tetmesh_get_index_base(mesh, index_base, stat)
    type(tetmesh_mesh), intent(in) :: mesh
    integer, intent(out) :: index_base
    integer, intent(out), optional :: stat
    integer(c_int) :: base, status

    base = -1
    status = c_get_index_base(mesh%handle, base)
    index_base = int(base)
    call finish(status, stat)
  end subroutine tetmesh_get_index_base

  ! Reads .mesh .meshb .node/.ele .vtu; the returned handle uses index base 1.
  subroutine tetmesh_read(mesh, path, stat)
    type(tetmesh_mesh), intent(out) :: mesh
    character(len=*), intent(in) :: path
    integer, intent(out), optional :: stat
    integer(c_int) :: status

    status = c_read(c_str(path), mesh%handle)
    call adopt_base_1(mesh%handle, status)
    call finish(status, stat)
  end subroutine tetmesh_read

  ! Volume mesh of a closed surface file (.off .stl .obj .mesh) by TetGen with the given
  ! switches (e.g. "pq1.414Y"); index base 1. TETMESH_ERROR_UNSUPPORTED without TetGen.
  subroutine tetmesh_generate_tetgen(mesh, surface_path, switches, stat)
    type(tetmesh_mesh), intent(out) :: mesh
    character(len=*), intent(in) :: surface_path, switches
    integer, intent(out), optional :: stat
    integer(c_int) :: status

    status = c_generate_tetgen(c_str(surface_path), c_str(switches), mesh%handle)
    call adopt_base_1(mesh%handle, status)
    call finish(status, stat)
  end subroutine tetmesh_generate_tetgen

  subroutine tetmesh_write(mesh, path, stat)
    type(tetmesh_mesh), intent(in) :: mesh
    character(len=*), intent(in) :: path
    integer, intent(out), optional :: stat
    call finish(c_write(mesh%handle, c_str(path)), stat)
  end subroutine tetmesh_write

  ! ---- constraints ----

  subroutine tetmesh_set_boundary(mesh, ntri, tri, tags, stat)
    type(tetmesh_mesh), intent(inout) :: mesh
    integer(c_int64_t), intent(in) :: ntri
    integer(c_int32_t), intent(in) :: tri(3, *)
    integer(c_int32_t), intent(in), optional, target :: tags(*)
    integer, intent(out), optional :: stat
    type(c_ptr) :: tags_ptr

    tags_ptr = c_null_ptr
    if (present(tags)) tags_ptr = c_loc(tags(1))
    call finish(c_set_boundary(mesh%handle, ntri, tri, tags_ptr), stat)
  end subroutine tetmesh_set_boundary

  ! Replaces the set of fixed nodes (ids in base 1); n == 0 clears it.
  subroutine tetmesh_set_fixed_nodes(mesh, n, nodes, stat)
    type(tetmesh_mesh), intent(inout) :: mesh
    integer(c_int64_t), intent(in) :: n
    integer(c_int32_t), intent(in) :: nodes(*)
    integer, intent(out), optional :: stat
    call finish(c_set_fixed_nodes(mesh%handle, n, nodes), stat)
  end subroutine tetmesh_set_fixed_nodes

  ! ---- optimization ----

  ! Runs the optimizer. stat gets TETMESH_OK, TETMESH_STOPPED_EARLY (> 0, mesh valid and
  ! improved), TETMESH_CANCELLED (the callback asked to stop; mesh valid, report filled) or an
  ! error. A cancel is the caller's own request, so it never triggers error stop.
  subroutine tetmesh_optimize(mesh, options, report, progress, user_data, stat)
    type(tetmesh_mesh), intent(inout) :: mesh
    type(tetmesh_options), intent(in), optional :: options
    type(tetmesh_report), intent(out), optional, target :: report
    procedure(tetmesh_progress_callback), optional :: progress
    type(c_ptr), intent(in), optional :: user_data
    integer, intent(out), optional :: stat
    type(c_ptr) :: options_ptr, report_ptr, data_ptr
    type(c_funptr) :: progress_ptr
    integer(c_int) :: status

    options_ptr = c_null_ptr
    report_ptr = c_null_ptr
    progress_ptr = c_null_funptr
    data_ptr = c_null_ptr
    if (present(options)) options_ptr = options%handle
    if (present(report)) then
      report%struct_size = c_sizeof(report)  ! the library fills only what fits
      report_ptr = c_loc(report)
    end if
    if (present(progress)) progress_ptr = c_funloc(progress)
    if (present(user_data)) data_ptr = user_data

    status = c_optimize(mesh%handle, options_ptr, report_ptr, progress_ptr, data_ptr)
    if (status == TETMESH_CANCELLED .and. .not. present(stat)) status = TETMESH_OK
    call finish(status, stat)
  end subroutine tetmesh_optimize

  ! Per-handle log sink: callback(level, message, user_data) gets the messages with level <=
  ! max_level (default TETMESH_LOG_INFO); without callback the handle is silent again (the
  ! default). Clones (tetmesh_clone) keep the sink.
  subroutine tetmesh_set_log_callback(mesh, callback, max_level, user_data, stat)
    type(tetmesh_mesh), intent(inout) :: mesh
    procedure(tetmesh_log_callback), optional :: callback
    integer, intent(in), optional :: max_level
    type(c_ptr), intent(in), optional :: user_data
    integer, intent(out), optional :: stat
    type(c_funptr) :: fn_ptr
    type(c_ptr) :: data_ptr
    integer(c_int) :: level

    fn_ptr = c_null_funptr
    data_ptr = c_null_ptr
    level = TETMESH_LOG_INFO
    if (present(callback)) fn_ptr = c_funloc(callback)
    if (present(user_data)) data_ptr = user_data
    if (present(max_level)) level = int(max_level, c_int)
    call finish(c_set_log_callback(mesh%handle, fn_ptr, data_ptr, level), stat)
  end subroutine tetmesh_set_log_callback

  ! ---- quality ----

  ! Max cost c_W over all tets; per_tet (optional) gets one value per tet, size(per_tet) is
  ! the capacity.
  subroutine tetmesh_cost(mesh, max_cost, per_tet, stat)
    type(tetmesh_mesh), intent(in) :: mesh
    real(c_double), intent(out) :: max_cost
    real(c_double), intent(inout), optional, contiguous, target :: per_tet(:)
    integer, intent(out), optional :: stat
    real(c_double), target :: empty(1)
    type(c_ptr) :: per_tet_ptr
    integer(c_int64_t) :: capacity

    per_tet_ptr = c_null_ptr
    capacity = 0
    if (present(per_tet)) then
      ! A zero-size array still asks for values: pass a real pointer with capacity 0.
      per_tet_ptr = c_loc(empty)
      capacity = size(per_tet, kind=c_int64_t)
      if (capacity > 0) per_tet_ptr = c_loc(per_tet)
    end if
    call finish(c_cost(mesh%handle, capacity, per_tet_ptr, max_cost), stat)
  end subroutine tetmesh_cost

  ! One measure (TETMESH_MEASURE_*) per tet into per_tet, in tet order; size(per_tet) is the
  ! capacity.
  subroutine tetmesh_tet_measure(mesh, measure, per_tet, stat)
    type(tetmesh_mesh), intent(in) :: mesh
    integer, intent(in) :: measure
    real(c_double), intent(inout), contiguous :: per_tet(:)
    integer, intent(out), optional :: stat
    call finish(c_tet_measure(mesh%handle, int(measure, c_int), size(per_tet, kind=c_int64_t), &
                              per_tet), stat)
  end subroutine tetmesh_tet_measure

  subroutine tetmesh_quality(mesh, stats, stat)
    type(tetmesh_mesh), intent(in) :: mesh
    type(tetmesh_quality_stats), intent(out) :: stats
    integer, intent(out), optional :: stat
    stats%struct_size = c_sizeof(stats)
    call finish(c_quality(mesh%handle, stats), stat)
  end subroutine tetmesh_quality

  ! Full validity check; bad_tet (optional) = offending tet (base 1) or -1.
  subroutine tetmesh_check(mesh, bad_tet, stat)
    type(tetmesh_mesh), intent(in) :: mesh
    integer(c_int64_t), intent(out), optional :: bad_tet
    integer, intent(out), optional :: stat
    integer(c_int64_t) :: bad
    integer(c_int) :: status

    status = c_check(mesh%handle, bad)
    if (present(bad_tet)) bad_tet = bad
    call finish(status, stat)
  end subroutine tetmesh_check

  ! ---- arrays back ----

  subroutine tetmesh_get_sizes(mesh, nnodes, ntets, stat)
    type(tetmesh_mesh), intent(in) :: mesh
    integer(c_int64_t), intent(out) :: nnodes, ntets
    integer, intent(out), optional :: stat
    call finish(c_get_sizes(mesh%handle, nnodes, ntets), stat)
  end subroutine tetmesh_get_sizes

  ! Copies the coordinates into xyz(3, n) (n >= nnodes: capacity size(xyz) / 3 nodes).
  subroutine tetmesh_get_nodes(mesh, xyz, stat)
    type(tetmesh_mesh), intent(in) :: mesh
    real(c_double), intent(inout), contiguous :: xyz(:, :)
    integer, intent(out), optional :: stat
    call finish(c_get_nodes(mesh%handle, size(xyz, kind=c_int64_t) / 3, xyz), stat)
  end subroutine tetmesh_get_nodes

  ! Copies the tets into tets(4, m) (base 1) and, if present, the region refs(m); the capacity
  ! is what both arrays hold, m >= the tet count.
  subroutine tetmesh_get_tets(mesh, tets, refs, stat)
    type(tetmesh_mesh), intent(in) :: mesh
    integer(c_int32_t), intent(inout), contiguous :: tets(:, :)
    integer(c_int32_t), intent(inout), optional, contiguous, target :: refs(:)
    integer, intent(out), optional :: stat
    integer(c_int32_t), target :: empty(1)
    type(c_ptr) :: refs_ptr
    integer(c_int64_t) :: capacity

    refs_ptr = c_null_ptr
    capacity = size(tets, kind=c_int64_t) / 4
    if (present(refs)) then
      capacity = min(capacity, size(refs, kind=c_int64_t))
      refs_ptr = c_loc(empty)
      if (size(refs) > 0) refs_ptr = c_loc(refs)
    end if
    call finish(c_get_tets(mesh%handle, capacity, tets, refs_ptr), stat)
  end subroutine tetmesh_get_tets

  ! Number of boundary triangles (hull, region interfaces and declared ones).
  subroutine tetmesh_get_boundary_sizes(mesh, ntri, stat)
    type(tetmesh_mesh), intent(in) :: mesh
    integer(c_int64_t), intent(out) :: ntri
    integer, intent(out), optional :: stat
    call finish(c_get_boundary_sizes(mesh%handle, ntri), stat)
  end subroutine tetmesh_get_boundary_sizes

  ! Copies the boundary triangles into tris(3, k) (base 1) and, if present, tags(k); the
  ! capacity is what both arrays hold, k >= the triangle count.
  subroutine tetmesh_get_boundary(mesh, tris, tags, stat)
    type(tetmesh_mesh), intent(in) :: mesh
    integer(c_int32_t), intent(inout), contiguous :: tris(:, :)
    integer(c_int32_t), intent(inout), optional, contiguous, target :: tags(:)
    integer, intent(out), optional :: stat
    integer(c_int32_t), target :: empty(1)
    type(c_ptr) :: tags_ptr
    integer(c_int64_t) :: capacity

    tags_ptr = c_null_ptr
    capacity = size(tris, kind=c_int64_t) / 3
    if (present(tags)) then
      capacity = min(capacity, size(tags, kind=c_int64_t))
      tags_ptr = c_loc(empty)
      if (size(tags) > 0) tags_ptr = c_loc(tags)
    end if
    call finish(c_get_boundary(mesh%handle, capacity, tris, tags_ptr), stat)
  end subroutine tetmesh_get_boundary

  subroutine tetmesh_get_fixed_node_count(mesh, n, stat)
    type(tetmesh_mesh), intent(in) :: mesh
    integer(c_int64_t), intent(out) :: n
    integer, intent(out), optional :: stat
    call finish(c_get_fixed_node_count(mesh%handle, n), stat)
  end subroutine tetmesh_get_fixed_node_count

  ! Copies the fixed node ids (base 1, increasing) into nodes(k), k >= the fixed node count.
  subroutine tetmesh_get_fixed_nodes(mesh, nodes, stat)
    type(tetmesh_mesh), intent(in) :: mesh
    integer(c_int32_t), intent(inout), contiguous :: nodes(:)
    integer, intent(out), optional :: stat
    call finish(c_get_fixed_nodes(mesh%handle, size(nodes, kind=c_int64_t), nodes), stat)
  end subroutine tetmesh_get_fixed_nodes


end module tetmesh_mesh_calls
