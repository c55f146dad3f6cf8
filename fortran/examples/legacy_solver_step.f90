! The mesh step of a legacy CFD solver, written against the tetmesh Fortran module:
! read a mesh, pin the boundary and a few interior probe nodes, optimize with a progress
! callback, read the arrays back and check what the library promises.
!
! Usage: legacy_solver_step mesh_file [output_file]
! Exit: stop 0 when every check passes, error stop 1 with a message otherwise.
module solver_progress
  use, intrinsic :: iso_c_binding
  use tetmesh
  implicit none
  private
  public :: count_progress

contains

  ! Progress callback: user_data points at the solver's call counter.
  function count_progress(info, user_data) bind(C) result(cancel)
    type(tetmesh_progress), intent(in) :: info
    type(c_ptr), value :: user_data
    integer(c_int) :: cancel
    integer(c_int), pointer :: calls

    call c_f_pointer(user_data, calls)
    calls = calls + 1
    ! A fraction outside [0, 1] would mean a mismatched struct layout: flag it for the solver.
    if (info%fraction < 0 .or. info%fraction > 1) calls = -huge(calls)
    cancel = 0  ! never cancel
  end function count_progress

end module solver_progress

program legacy_solver_step
  use, intrinsic :: iso_c_binding
  use tetmesh
  use solver_progress
  implicit none

  type(tetmesh_mesh) :: mesh, copy
  type(tetmesh_options) :: opts
  type(tetmesh_report) :: report
  type(tetmesh_quality_stats) :: q_before, q_after
  character(len=1024) :: path, out_path
  integer(c_int64_t) :: nnodes, ntets, ntri, nfixed, nn_after, nt_after, nfixed_after, bad_tet
  real(c_double), allocatable :: xyz(:, :), xyz_after(:, :), cost_per_tet(:)
  integer(c_int32_t), allocatable :: tets(:, :), tris(:, :), fixed(:), interior(:)
  integer(c_int32_t) :: bad_ids(1)
  logical, allocatable :: on_boundary(:)
  real(c_double) :: cost_before, cost_after
  integer(c_int), target :: calls
  integer :: ierr, i, ninterior

  if (command_argument_count() < 1) call fail("usage: legacy_solver_step mesh_file [output_file]")
  call get_command_argument(1, path)
  print '(a,i0)', "tetmesh library version ", tetmesh_version()

  ! ---- read the mesh and copy its arrays into the solver's own storage ----
  call tetmesh_read(mesh, path)  ! no stat: a failure stops with the library's message
  call tetmesh_get_sizes(mesh, nnodes, ntets)
  allocate(xyz(3, nnodes), tets(4, ntets))
  call tetmesh_get_nodes(mesh, xyz)
  call tetmesh_get_tets(mesh, tets)
  print '(a,i0,a,i0,a)', "read ", nnodes, " nodes, ", ntets, " tets"

  ! ---- fixed nodes: every boundary node plus three interior probe nodes ----
  call tetmesh_get_boundary_sizes(mesh, ntri)
  allocate(tris(3, ntri), on_boundary(nnodes))
  call tetmesh_get_boundary(mesh, tris)
  on_boundary = .false.
  do i = 1, int(ntri)
    on_boundary(tris(:, i)) = .true.  ! ids are in base 1: straight Fortran subscripts
  end do
  ! Probe nodes stand in for a solver's monitor points: first, middle and last interior node.
  ninterior = count(.not. on_boundary)
  if (ninterior < 3) call fail("the mesh has fewer than 3 interior nodes")
  allocate(interior(ninterior), fixed(nnodes - ninterior + 3))
  nfixed = 0
  ninterior = 0
  do i = 1, int(nnodes)
    if (on_boundary(i)) then
      nfixed = nfixed + 1
      fixed(nfixed) = int(i, c_int32_t)
    else
      ninterior = ninterior + 1
      interior(ninterior) = int(i, c_int32_t)
    end if
  end do
  fixed(nfixed + 1:) = [interior(1), interior((ninterior + 1) / 2), interior(ninterior)]
  nfixed = nfixed + 3
  call tetmesh_set_fixed_nodes(mesh, nfixed, fixed)
  print '(a,i0,a,i0,a)', "fixed ", nfixed, " nodes (", ntri, " boundary triangles)"

  ! ---- the solver's own arrays give the same mesh (index base 1, no copies) ----
  call tetmesh_create(copy, nnodes, xyz, ntets, tets)
  call tetmesh_set_boundary(copy, ntri, tris)
  call tetmesh_get_sizes(copy, nn_after, nt_after)
  if (nn_after /= nnodes .or. nt_after /= ntets) call fail("create: sizes differ from read")
  call tetmesh_check(copy)
  call tetmesh_destroy(copy)

  ! ---- a bad call with stat: negative status, a message, the handle untouched ----
  bad_ids(1) = 0  ! index base is 1
  call tetmesh_set_fixed_nodes(mesh, 1_c_int64_t, bad_ids, stat=ierr)
  if (ierr >= 0) call fail("set_fixed_nodes accepted node id 0")
  if (len(tetmesh_last_error()) == 0) call fail("no last_error after a failed call")
  print '(a,i0,2a)', "expected failure, stat ", ierr, ": ", tetmesh_last_error()
  bad_ids(1) = int(nnodes + 1, c_int32_t)
  call tetmesh_set_fixed_nodes(mesh, 1_c_int64_t, bad_ids, stat=ierr)
  if (ierr >= 0) call fail("set_fixed_nodes accepted node id nnodes + 1")
  call tetmesh_get_fixed_node_count(mesh, nfixed_after)
  if (nfixed_after /= nfixed) call fail("a failed set_fixed_nodes changed the fixed nodes")

  ! ---- options by key; an unknown key is an error, not a crash ----
  call tetmesh_options_create(opts)
  call tetmesh_options_set_int(opts, "cycles", 4)
  call tetmesh_options_set_int(opts, "sweeps", 2)
  call tetmesh_options_set_int(opts, "no_such_key", 1, stat=ierr)
  if (ierr >= 0) call fail("options_set_int accepted an unknown key")

  ! ---- optimize ----
  call tetmesh_cost(mesh, cost_before)
  call tetmesh_quality(mesh, q_before)
  calls = 0
  call tetmesh_optimize(mesh, opts, report, count_progress, c_loc(calls), stat=ierr)
  if (ierr < 0) call fail("optimize failed: " // tetmesh_last_error())
  print '(a,i0,3a,i0,a)', "optimize: status ", ierr, ", ", &
      tetmesh_stop_reason_string(report%stop_reason), ", ", report%cycles_run, " cycles"
  print '(a,es12.5,a,es12.5,a,i0,a)', "max cost ", report%initial_max_cost, " -> ", &
      report%final_max_cost, " (", calls, " progress calls)"

  ! ---- read the result back and check it ----
  call tetmesh_get_sizes(mesh, nn_after, nt_after)  ! flips change the tet count
  allocate(cost_per_tet(nt_after), xyz_after(3, nn_after))
  call tetmesh_cost(mesh, cost_after, cost_per_tet)
  if (maxval(cost_per_tet) /= cost_after) call fail("per-tet costs disagree with the max cost")
  call tetmesh_quality(mesh, q_after)
  call tetmesh_get_nodes(mesh, xyz_after)
  deallocate(tets)
  allocate(tets(4, nt_after))
  call tetmesh_get_tets(mesh, tets)
  call tetmesh_check(mesh, bad_tet, stat=ierr)
  if (ierr /= TETMESH_OK) call fail("check failed: " // tetmesh_last_error())

  if (nn_after /= nnodes) call fail("the node count changed")
  ! Fixed nodes must be bit-identical: exact comparison is the point here.
  if (.not. all(xyz_after(:, fixed) == xyz(:, fixed))) call fail("a fixed node moved")
  if (cost_after > cost_before) call fail("the max cost got worse")
  if (report%final_max_cost > report%initial_max_cost) call fail("report: max cost got worse")
  if (calls < 0) call fail("the progress callback saw a fraction outside [0, 1]")
  if (calls < 1) call fail("the progress callback was never called")
  if (q_after%node_count /= nnodes .or. q_after%tet_count /= nt_after) &
      call fail("quality counts disagree with get_sizes")
  if (q_after%inverted /= 0) call fail("inverted tets after optimize")
  if (any(tets < 1) .or. any(tets > nn_after)) call fail("tet node ids out of base-1 range")
  print '(a,f8.3,a,f8.3)', "median WCN ", q_before%wcn(4), " -> ", q_after%wcn(4)

  if (command_argument_count() >= 2) then
    call get_command_argument(2, out_path)
    call tetmesh_write(mesh, out_path)
  end if

  call tetmesh_options_destroy(opts)
  call tetmesh_destroy(mesh)
  print '(a)', "legacy_solver_step: all checks passed"
  stop 0

contains

  subroutine fail(msg)
    character(len=*), intent(in) :: msg
    write (*, '(2a)') "legacy_solver_step: FAILED: ", msg
    error stop 1
  end subroutine fail

end program legacy_solver_step
